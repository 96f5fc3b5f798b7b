#pragma once
// One table of fields per options struct (docs/architecture.md, "Adding an
// option"), in the manner of COLMAP's OptionManager: each field's settings
// section and key, its command-line flag, its help line, how to reach the
// member, and the range the GUI offers. The command line (app/option_cli.h),
// the settings file (pipeline/settings_io.h) and the GUI controls are all
// generated from the tables, so a field added to a table appears in all three.
// Validity stays with the options struct's Check(): the table says where a
// field lives, not what it may hold.
//
//   const OptionTable<TrackerOptions>& t = TrackerFields();
//   for (const auto& f : t.fields) std::printf("%s.%s = %s\n", f.section.c_str(), f.key.c_str(),
//                                              FormatOptionValue(f.get(options)).c_str());

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/common/number_format.h"

namespace hgpt {

enum class OptionType { kBool, kInt, kUInt64, kDouble, kChoice };

// The value of one field; a choice (an enum) is held by its name.
using OptionValue = std::variant<bool, int, uint64_t, double, std::string>;

// Where a field is stored in one options object, for binders that write in
// place (the command line); a choice has no plain storage (std::monostate).
using OptionStorage = std::variant<std::monostate, bool*, int*, uint64_t*, double*>;

// The values an enum field may take, by name.
struct OptionChoice {
  std::string name;  // in files and on the command line ("mog2")
  int value = 0;     // the enum's value
};

// What the GUI offers for a numeric field (a slider); min == max: no control.
struct OptionGuiRange {
  double min = 0.0;
  double max = 0.0;
  bool logarithmic = false;
  // The text of the checkbox for an int field's lone valid value below a
  // gap Check() rejects (0 = "full size" for the working height); empty: "off".
  std::string off_label = "";
};

template <typename Options>
struct OptionField {
  OptionType type = OptionType::kDouble;
  std::string section;  // settings-file section ("tracker", "view_prior", "detector")
  std::string key;      // key within the section
  std::string flag;     // command-line long flag without "--" ("" = not on the command line)
  std::string help;     // one line
  std::vector<OptionChoice> choices;  // kChoice only
  OptionGuiRange gui;   // numeric fields; a bool is a checkbox when gui_checkbox
  bool gui_checkbox = false;
  std::function<OptionValue(const Options&)> get;
  // Stores a value of the field's type (a choice by one of its names);
  // throws std::invalid_argument for a value of another type or an unknown choice.
  std::function<void(Options&, const OptionValue&)> set;
  std::function<OptionStorage(Options&)> storage;

  // "section.key".
  std::string Path() const { return section + "." + key; }
};

template <typename Options>
struct OptionTable {
  std::vector<OptionField<Options>> fields;

  // The field at "section.key", or nullptr.
  const OptionField<Options>* Find(const std::string& path) const {
    for (const auto& f : fields)
      if (f.Path() == path) return &f;
    return nullptr;
  }
};

namespace internal {

template <typename T>
constexpr OptionType OptionTypeOf() {
  if constexpr (std::is_same_v<T, bool>) return OptionType::kBool;
  else if constexpr (std::is_same_v<T, int>) return OptionType::kInt;
  else if constexpr (std::is_same_v<T, uint64_t>) return OptionType::kUInt64;
  else {
    static_assert(std::is_same_v<T, double>, "option fields are bool, int, uint64_t, double or a choice");
    return OptionType::kDouble;
  }
}

}  // namespace internal

// A bool, int, uint64_t or double field. `access` is a generic lambda
// returning a reference to the member of a (const or not) options object:
//   [](auto& o) -> auto& { return o.likelihood.sigma_px; }
template <typename Options, typename Access>
OptionField<Options> MakeOptionField(std::string section, std::string key, std::string flag, std::string help,
                                     Access access, OptionGuiRange gui = {}) {
  using T = std::remove_cvref_t<decltype(access(std::declval<Options&>()))>;
  OptionField<Options> f;
  f.type = internal::OptionTypeOf<T>();
  f.section = std::move(section);
  f.key = std::move(key);
  f.flag = std::move(flag);
  f.help = std::move(help);
  f.gui = gui;
  f.gui_checkbox = std::is_same_v<T, bool> && gui.max > gui.min;
  f.get = [access](const Options& o) { return OptionValue(T(access(o))); };
  f.set = [access, path = f.section + "." + f.key](Options& o, const OptionValue& v) {
    if (!std::holds_alternative<T>(v)) throw std::invalid_argument(path + ": value of the wrong type");
    access(o) = std::get<T>(v);
  };
  f.storage = [access](Options& o) { return OptionStorage(&access(o)); };
  return f;
}

// An enum field stored by name.
template <typename Options, typename Access>
OptionField<Options> MakeChoiceField(std::string section, std::string key, std::string flag, std::string help,
                                     Access access, std::vector<OptionChoice> choices) {
  using E = std::remove_cvref_t<decltype(access(std::declval<Options&>()))>;
  static_assert(std::is_enum_v<E>, "a choice field is an enum");
  OptionField<Options> f;
  f.type = OptionType::kChoice;
  f.section = std::move(section);
  f.key = std::move(key);
  f.flag = std::move(flag);
  f.help = std::move(help);
  f.choices = std::move(choices);
  f.get = [access, choices = f.choices](const Options& o) {
    for (const OptionChoice& c : choices)
      if (c.value == static_cast<int>(access(o))) return OptionValue(c.name);
    return OptionValue(std::to_string(static_cast<int>(access(o))));  // a value outside the table: Check() reports it
  };
  f.set = [access, choices = f.choices, path = f.section + "." + f.key](Options& o, const OptionValue& v) {
    if (const auto* name = std::get_if<std::string>(&v)) {
      for (const OptionChoice& c : choices) {
        if (c.name == *name) {
          access(o) = static_cast<E>(c.value);
          return;
        }
      }
    }
    throw std::invalid_argument(path + ": not one of its choices");
  };
  f.storage = [](Options&) { return OptionStorage(); };
  return f;
}

// The fields of an inner table reached through `access` from an outer
// struct (the tracker's fields as fields of the app's settings).
template <typename Outer, typename Inner, typename Access>
void AppendOptionFields(const OptionTable<Inner>& inner, Access access, OptionTable<Outer>* outer) {
  for (const OptionField<Inner>& i : inner.fields) {
    OptionField<Outer> o;
    o.type = i.type;
    o.section = i.section;
    o.key = i.key;
    o.flag = i.flag;
    o.help = i.help;
    o.choices = i.choices;
    o.gui = i.gui;
    o.gui_checkbox = i.gui_checkbox;
    o.get = [get = i.get, access](const Outer& s) { return get(access(s)); };
    o.set = [set = i.set, access](Outer& s, const OptionValue& v) { set(access(s), v); };
    o.storage = [storage = i.storage, access](Outer& s) { return storage(access(s)); };
    outer->fields.push_back(std::move(o));
  }
}

// Copies one field from `from` to `to`.
template <typename Options>
void CopyOptionField(const OptionField<Options>& field, const Options& from, Options* to) {
  field.set(*to, field.get(from));
}

// The value as text: "true"/"false", integers in full, doubles in the
// shortest form that reads back to the same value, choices by name.
inline std::string FormatOptionValue(const OptionValue& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(int i) const { return std::to_string(i); }
    std::string operator()(uint64_t u) const { return std::to_string(u); }
    std::string operator()(double d) const { return FormatNumber(d); }
    std::string operator()(const std::string& s) const { return s; }
  };
  return std::visit(Visitor{}, value);
}

}  // namespace hgpt
