// The curvature at a star point, measured (issue 15, point 1): the largest mean curvature over
// the sectors at parameter distance d from the star point along each sector's diagonal, for
// valences 3, 5 and 6 on the star nets of the tests, written as an SVG plot of log10 |H| against
// log10 d (docs/images/star_curvature.svg). The D-patch is G1 there, not curvature continuous:
// the curves run parallel to a line of slope -1 (|H| ~ 1/d).
//   loftsman_star_curvature OUT.svg

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "loftsman/hull/plot.h"
#include "loftsman/star/star_region.h"
#include "support/star_net.h"
#include "support/star_surface.h"

using namespace loftsman;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: loftsman_star_curvature OUT.svg\n");
    return 2;
  }
  std::vector<PlotSeries> series;
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c"};
  int c = 0;
  double anchor_x = 0, anchor_y = 0;
  for (int n : {3, 5, 6}) {
    const loftsman::testing::StarNet net = loftsman::testing::make_star_net(n);
    const TMesh& m = net.ts.mesh();
    const loftsman::testing::StarSurface s(net,
                                           star_elements(m, net.ts.knots(), net.ts.face_frames(),
                                                         star_region(m, net.vertex(0, 0, 0))));
    PlotSeries p("valence " + std::to_string(n), {}, {}, colours[c++]);
    for (int i = 0; i <= 32; ++i) {
      const double d = std::pow(10.0, -4.0 + 3.7 * i / 32);  // 1e-4 to 0.5
      double h = 0;
      for (int k = 0; k < n; ++k)
        h = std::max(h, std::abs(loftsman::testing::curvatures(s.at(k, d, d, 0, 0))[0]));
      p.x.push_back(std::log10(d));
      p.y.push_back(std::log10(h));
      std::printf("%d %.6g %.6g\n", n, d, h);
    }
    if (n == 3) anchor_x = p.x.front(), anchor_y = p.y.front();
    series.push_back(std::move(p));
  }
  series.emplace_back("slope -1 (|H| ~ 1/d)", std::vector<double>{anchor_x, anchor_x + 3.7},
                      std::vector<double>{anchor_y, anchor_y - 3.7}, "#7f7f7f", false, true);
  PlotOptions o;
  o.title = "Mean curvature near a star point (D-patch)";
  o.x_label = "log10 d, parameter distance from the star point (spoke intervals 1)";
  o.y_label = "log10 max |H| over the sectors (per unit length)";
  o.legend_at = "top-right";
  std::ofstream(argv[1]) << line_plot_svg(series, o);
  return 0;
}
