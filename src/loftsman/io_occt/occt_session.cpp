#include "loftsman/io_occt/occt_session.h"

#include <Interface_Static.hxx>
#include <Message.hxx>
#include <cctype>

#include "loftsman/core/errors.h"

namespace loftsman::occt_detail {

const UnitInfo* find_unit(std::string_view name) {
  for (const UnitInfo& u : kUnits)
    if (name == u.name) return &u;
  return nullptr;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string our_unit_from_name(std::string name, double* mm_out) {
  name = lower(std::move(name));
  struct Alias {
    const char* alias;
    const char* unit;
    double mm;
  };
  static constexpr Alias kAliases[] = {
      {"m", "m", 1000.0},        {"metre", "m", 1000.0},     {"meter", "m", 1000.0},
      {"mm", "mm", 1.0},         {"millimetre", "mm", 1.0},  {"millimeter", "mm", 1.0},
      {"cm", "cm", 10.0},        {"centimetre", "cm", 10.0}, {"centimeter", "cm", 10.0},
      {"ft", "ft", 304.8},       {"foot", "ft", 304.8},      {"feet", "ft", 304.8},
      {"in", "in", 25.4},        {"inch", "in", 25.4},       {"inches", "in", 25.4},
      {"km", "", 1e6},           {"kilometre", "", 1e6},     {"kilometer", "", 1e6},
      {"mi", "", 1609344.0},     {"mile", "", 1609344.0},    {"mil", "", 0.0254},
      {"um", "", 0.001},         {"micron", "", 0.001},      {"micrometre", "", 0.001},
      {"micrometer", "", 0.001}, {"uin", "", 0.0000254},     {"microinch", "", 0.0000254}};
  for (const Alias& a : kAliases)
    if (name == a.alias) {
      if (mm_out) *mm_out = a.mm;
      return a.unit;
    }
  if (mm_out) *mm_out = 0;
  return {};
}

std::string iges_flag_name(int flag) {
  switch (flag) {
    case 1:
      return "inch";
    case 2:
      return "mm";
    case 4:
      return "ft";
    case 5:
      return "mi";
    case 6:
      return "m";
    case 7:
      return "km";
    case 8:
      return "mil";
    case 9:
      return "um";
    case 10:
      return "cm";
    case 11:
      return "uin";
    default:
      return {};
  }
}

std::mutex& occt_mutex() {
  static std::mutex m;
  return m;
}

StaticGuard::StaticGuard(std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (Interface_Static::IsPresent(n)) saved_.emplace_back(n, Interface_Static::CVal(n));
}

StaticGuard::~StaticGuard() {
  for (const auto& [name, value] : saved_) Interface_Static::SetCVal(name.c_str(), value.c_str());
}

QuietMessenger::QuietMessenger() : messenger_(Message::DefaultMessenger()) {
  if (messenger_.IsNull()) return;
  saved_ = messenger_->Printers();
  messenger_->ChangePrinters().Clear();
}

QuietMessenger::~QuietMessenger() {
  if (!messenger_.IsNull()) messenger_->ChangePrinters() = saved_;
}

CNumericLocale::CNumericLocale()
    : c_(::newlocale(LC_NUMERIC_MASK, "C", static_cast<locale_t>(nullptr))) {
  if (c_) old_ = ::uselocale(c_);
}

CNumericLocale::~CNumericLocale() {
  if (!c_) return;
  ::uselocale(old_);
  ::freelocale(c_);
}

void set_static(const char* name, const char* value, const std::filesystem::path& path) {
  if (!Interface_Static::SetCVal(name, value))
    throw IoError(FileLocation{path.string(), 0, ""},
                  std::string("OpenCASCADE refused the setting ") + name + " = " + value);
}

std::string failure_text(const Standard_Failure& e) {
  const char* m = e.GetMessageString();
  std::string s = e.DynamicType()->Name();
  if (m && *m) s += std::string(": ") + m;
  return s;
}

}  // namespace loftsman::occt_detail

#if defined(LOFTSMAN_SANITIZE)
// LeakSanitizer settings of every program that links this adapter (sanitizer builds only).
// OpenCASCADE's data-exchange controllers allocate their settings and editors once per process
// and never free them (a constant ~3 KB, whatever the number of calls). Those allocations are
// suppressed by the OpenCASCADE functions that make them; anything reached from our code through
// other paths is still reported. OpenCASCADE is built without frame pointers, so the slow
// unwinder is needed for the stacks to reach those functions.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:Interface_Static::Init\n"
         "leak:STEPControl_Controller::STEPControl_Controller\n"
         "leak:IGESControl_Controller::IGESControl_Controller\n"
         "leak:XSAlgo::Init\n"
         "leak:STEPConstruct_ContextTool::GetDefaultAxis\n"
         "leak:IFSelect_Editor::IFSelect_Editor\n"
         "leak:GeomToStep_MakeDirection::GeomToStep_MakeDirection\n";
}
extern "C" const char* __asan_default_options() {
  return "fast_unwind_on_malloc=0";
}
// print_suppressions=0: the statistics would otherwise land on stderr of every run, where the
// command line promises one line per error.
extern "C" const char* __lsan_default_options() {
  return "fast_unwind_on_malloc=0:print_suppressions=0";
}
#endif
