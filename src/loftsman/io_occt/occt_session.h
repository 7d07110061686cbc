#pragma once
/// \file occt_session.h
/// Internal to io_occt: what IGES/STEP export (cad_export.cpp) and import (cad_import.cpp) share
/// around OpenCASCADE. Its data-exchange settings are process-wide (Interface_Static), so every
/// export and import holds one lock (occt_mutex) and restores what it changed (StaticGuard); its
/// translators print to stdout (QuietMessenger) and read and write reals by the C locale
/// (CNumericLocale). Also: the length units as IGES, STEP and OpenCASCADE name them, and its
/// exceptions as text.

#include <locale.h>

#include <Message_Messenger.hxx>
#include <Standard_Failure.hxx>
#include <array>
#include <filesystem>
#include <initializer_list>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace loftsman::occt_detail {

// -- units -------------------------------------------------------------------------------------

struct UnitInfo {
  const char* name;  // Model::units
  double mm;         // length of one unit in millimetres
  const char* occt;  // Interface_Static enum value (write.*.unit, xstep.cascade.unit)
  const char* long_name;
};

inline constexpr std::array<UnitInfo, 5> kUnits{{{"m", 1000.0, "M", "metres"},
                                                 {"mm", 1.0, "MM", "millimetres"},
                                                 {"cm", 10.0, "CM", "centimetres"},
                                                 {"ft", 304.8, "FT", "feet"},
                                                 {"in", 25.4, "INCH", "inches"}}};

/// One of kUnits by its Model::units name, or null.
const UnitInfo* find_unit(std::string_view name);

std::string lower(std::string s);

/// A file's length unit as our name, from an IGES unit flag / name or a STEP unit name; empty if
/// it is none of ours. `mm_out` receives its size in millimetres when known (0 otherwise).
std::string our_unit_from_name(std::string name, double* mm_out);

/// IGES global section field 14 (unit flag), 1..11, as a unit name; empty for another flag.
std::string iges_flag_name(int flag);

// -- OpenCASCADE process state -----------------------------------------------------------------

/// Held by every export and import for the whole call.
std::mutex& occt_mutex();

/// Restores the Interface_Static values it saved: the settings are process-wide.
class StaticGuard {
 public:
  explicit StaticGuard(std::initializer_list<const char*> names);
  StaticGuard(const StaticGuard&) = delete;
  StaticGuard& operator=(const StaticGuard&) = delete;
  ~StaticGuard();

 private:
  std::vector<std::pair<std::string, std::string>> saved_;
};

/// OpenCASCADE's translators print progress to stdout through the default messenger; a library
/// must not write there (a CLI may be printing JSON). Silenced for the scope, then restored.
class QuietMessenger {
 public:
  QuietMessenger();
  QuietMessenger(const QuietMessenger&) = delete;
  QuietMessenger& operator=(const QuietMessenger&) = delete;
  ~QuietMessenger();

 private:
  opencascade::handle<Message_Messenger> messenger_;
  Message_SequenceOfPrinters saved_;
};

/// IGES and STEP reals use a decimal point whatever the host program's locale (a GUI may have set
/// one with a decimal comma): C numerics for this thread, for the scope.
class CNumericLocale {
 public:
  CNumericLocale();
  CNumericLocale(const CNumericLocale&) = delete;
  CNumericLocale& operator=(const CNumericLocale&) = delete;
  ~CNumericLocale();

 private:
  locale_t c_;
  locale_t old_ = LC_GLOBAL_LOCALE;
};

/// Interface_Static::SetCVal. \throw IoError naming `path` when OpenCASCADE refuses the value.
void set_static(const char* name, const char* value, const std::filesystem::path& path);

/// The exception's type and message, e.g. "Standard_ConstructionError: ...".
std::string failure_text(const Standard_Failure& e);

}  // namespace loftsman::occt_detail
