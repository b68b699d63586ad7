// The three readers of a field list (core/fields.h): strict YAML reading with file:line:col
// errors (YamlReader), JSON writing (JsonWriter) and the key reference of docs/scene-keys.md
// (DocWriter). Every scene section is read, written and documented from its Fields() list.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <complex>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <typeindex>
#include <typeinfo>
#include <utility>
#include <variant>
#include <vector>

#include "engine/core/fields.h"
#include "engine/scene/scene_yaml.h"

namespace twin::engine {

// ---------------------------------------------------------------- traits
class KeyCollector;

template <class T, class = void>
struct HasFields : std::false_type {};
template <class T>
struct HasFields<T, std::void_t<decltype(std::declval<T&>().Fields(std::declval<KeyCollector&>()))>> : std::true_type {
};

template <class T, class = void>
struct HasValidate : std::false_type {};
template <class T>
struct HasValidate<T, std::void_t<decltype(std::declval<T&>().Validate())>> : std::true_type {};

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

template <class T>
struct IsVariant : std::false_type {};
template <class... Ts>
struct IsVariant<std::variant<Ts...>> : std::true_type {};

template <class T>
struct IsStructList : std::false_type {};
template <class T>
struct IsStructList<std::vector<T>> : HasFields<T> {};

template <class T, class = void>
struct IsDefault : std::false_type {};
template <class T>
struct IsDefault<T, std::void_t<decltype(T::kDefault)>> : std::bool_constant<T::kDefault> {};

template <class Variant>
const char* TagKey() {
  return std::variant_alternative_t<0, Variant>::kTag;
}

template <class... Ts>
std::string TagNames(const std::variant<Ts...>*) {
  std::string out;
  ((out += (out.empty() ? "" : ", ") + std::string(Ts::kName)), ...);
  return out;
}

using Poles = std::vector<std::complex<double>>;

// ---------------------------------------------------------------- key collection
// the keys a struct allows (the first pass of strict reading)
class KeyCollector {
 public:
  template <class T, class... R>
  void Field(const char* key, T&, R&&...) {
    keys.emplace_back(key);
  }
  template <class T, class... R>
  void Required(const char* key, T&, R&&...) {
    keys.emplace_back(key);
  }
  template <class E>
  void Enum(const char* key, E&, std::initializer_list<std::pair<E, const char*>>, const char*) {
    keys.emplace_back(key);
  }
  void Path(const char* key, std::string&, const char*) { keys.emplace_back(key); }
  std::vector<std::string> keys;
};

// ---------------------------------------------------------------- reading
struct ReadContext {
  std::string scene_dir;  // relative paths are taken from here
};

class YamlReader {
 public:
  // reads `s` from the map `node`: unknown keys, wrong types, missing required keys
  // and values out of range are SceneErrors at their location
  template <class S>
  static void ReadStruct(const SceneNode& node, S& s, const ReadContext& ctx, const char* extra_key = nullptr) {
    KeyCollector keys;
    S probe = s;
    probe.Fields(keys);
    if (extra_key) keys.keys.emplace_back(extra_key);
    node.AllowKeys(keys.keys);
    YamlReader reader(node, ctx);
    s.Fields(reader);
    if constexpr (HasValidate<S>::value) {
      if (std::optional<core::Problem> p = s.Validate()) FailAt(node, p->key, p->message);
    }
  }

  // the problem at `key` below `node` (a dotted path), or at node when it is absent
  [[noreturn]] static void FailAt(const SceneNode& node, const std::string& key, const std::string& message);

  template <class T>
  void Field(const char* key, T& value, const char* doc) {
    Field(key, value, core::Any(), doc);
  }
  template <class T>
  void Field(const char* key, T& value, core::Range range, const char*) {
    if (auto child = node_.Optional(key)) Read(*child, value, range);
  }
  template <class T>
  void Required(const char* key, T& value, const char* doc) {
    Required(key, value, core::Any(), doc);
  }
  template <class T>
  void Required(const char* key, T& value, core::Range range, const char*) {
    Read(node_.Child(key), value, range);
  }
  template <class E>
  void Enum(const char* key, E& value, std::initializer_list<std::pair<E, const char*>> names, const char*) {
    auto child = node_.Optional(key);
    if (!child) return;
    const std::string text = child->AsString();
    std::string known;
    for (const auto& [e, name] : names) {
      if (text == name) {
        value = e;
        return;
      }
      known += (known.empty() ? "" : ", ") + std::string(name);
    }
    child->Fail("'" + ShortText(text) + "' is not one of: " + known);
  }
  void Path(const char* key, std::string& value, const char*);

 private:
  YamlReader(const SceneNode& node, const ReadContext& ctx) : node_(node), ctx_(ctx) {}

  static void Read(const SceneNode& n, double& v, core::Range r);
  static void Read(const SceneNode& n, int& v, core::Range r);
  static void Read(const SceneNode& n, std::uint64_t& v, core::Range r);
  static void Read(const SceneNode& n, bool& v, core::Range);
  static void Read(const SceneNode& n, std::string& v, core::Range);
  static void Read(const SceneNode& n, std::vector<double>& v, core::Range r);
  static void Read(const SceneNode& n, std::vector<std::string>& v, core::Range);
  static void Read(const SceneNode& n, std::array<double, 3>& v, core::Range);
  static void Read(const SceneNode& n, Eigen::MatrixXd& v, core::Range);
  static void Read(const SceneNode& n, Poles& v, core::Range);

  // an optional key given as null is absent (`--set bench.sweep=null`)
  template <class T>
  void Read(const SceneNode& n, std::optional<T>& v, core::Range r) {
    if (n.IsNull()) {
      v.reset();
      return;
    }
    v.emplace();
    Read(n, *v, r);
  }
  template <class S, std::enable_if_t<HasFields<S>::value, int> = 0>
  void Read(const SceneNode& n, S& s, core::Range) {
    ReadStruct(n, s, ctx_);
  }
  template <class S, std::enable_if_t<HasFields<S>::value, int> = 0>
  void Read(const SceneNode& n, std::vector<S>& list, core::Range) {
    if (!n.IsSequence()) n.Fail("expected a list");
    list.clear();
    for (size_t i = 0; i < n.size(); ++i) {
      list.emplace_back();
      ReadStruct(n.At(i), list.back(), ctx_);
    }
  }
  template <class... Ts>
  void Read(const SceneNode& n, std::variant<Ts...>& v, core::Range) {
    using Variant = std::variant<Ts...>;
    const char* tag = TagKey<Variant>();
    if (!n.IsMap()) n.Fail(std::string("expected a map with '") + tag + "'");
    bool found = false;
    if (n.Has(tag)) {
      const std::string name = n.Child(tag).AsString();
      ((!found && name == Ts::kName ? (v.template emplace<Ts>(), found = true) : false), ...);
      if (!found) n.Child(tag).Fail("'" + ShortText(name) + "' is not one of: " + TagNames(static_cast<Variant*>(nullptr)));
    } else {
      ((!found && IsDefault<Ts>::value ? (v.template emplace<Ts>(), found = true) : false), ...);
      if (!found)
        n.Fail(std::string("missing required key '") + tag + "' (one of: " + TagNames(static_cast<Variant*>(nullptr)) +
               ")");
    }
    std::visit([&](auto& alt) { ReadStruct(n, alt, ctx_, tag); }, v);
  }

  SceneNode node_;
  const ReadContext& ctx_;
};

// ---------------------------------------------------------------- writing
nlohmann::json MatrixToJson(const Eigen::MatrixXd& M);

class JsonWriter {
 public:
  template <class S>
  static nlohmann::ordered_json Write(const S& s) {
    JsonWriter w;
    S copy = s;
    copy.Fields(w);
    return w.out_;
  }

  template <class T>
  void Field(const char* key, T& value, const char*) {
    Put(key, value, false);
  }
  template <class T>
  void Field(const char* key, T& value, core::Range, const char*) {
    Put(key, value, false);
  }
  template <class T>
  void Required(const char* key, T& value, const char*) {
    Put(key, value, true);
  }
  template <class T>
  void Required(const char* key, T& value, core::Range, const char*) {
    Put(key, value, true);
  }
  template <class E>
  void Enum(const char* key, E& value, std::initializer_list<std::pair<E, const char*>> names, const char*) {
    for (const auto& [e, name] : names)
      if (e == value) out_[key] = name;
  }
  void Path(const char* key, std::string& value, const char*) { out_[key] = value; }

  static nlohmann::ordered_json Value(double v) { return v; }
  static nlohmann::ordered_json Value(int v) { return v; }
  static nlohmann::ordered_json Value(std::uint64_t v) { return v; }
  static nlohmann::ordered_json Value(bool v) { return v; }
  static nlohmann::ordered_json Value(const std::string& v) { return v; }
  static nlohmann::ordered_json Value(const std::vector<double>& v) { return v; }
  static nlohmann::ordered_json Value(const std::vector<std::string>& v) { return v; }
  static nlohmann::ordered_json Value(const std::array<double, 3>& v) { return v; }
  static nlohmann::ordered_json Value(const Eigen::MatrixXd& v) { return nlohmann::ordered_json(MatrixToJson(v)); }
  static nlohmann::ordered_json Value(const Poles& v);
  template <class S, std::enable_if_t<HasFields<S>::value, int> = 0>
  static nlohmann::ordered_json Value(const S& s) {
    return Write(s);
  }
  template <class S, std::enable_if_t<HasFields<S>::value, int> = 0>
  static nlohmann::ordered_json Value(const std::vector<S>& list) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const S& s : list) out.push_back(Write(s));
    return out;
  }
  template <class... Ts>
  static nlohmann::ordered_json Value(const std::variant<Ts...>& v) {
    return std::visit(
        [](const auto& alt) {
          using Alt = std::decay_t<decltype(alt)>;
          nlohmann::ordered_json j = {{Alt::kTag, Alt::kName}};
          j.update(Write(alt));
          return j;
        },
        v);
  }

 private:
  template <class T>
  void Put(const char* key, const T& value, bool required) {
    if constexpr (IsOptional<T>::value) {
      if (value) out_[key] = Value(*value);
    } else if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {
      if (required || value.size() > 0) out_[key] = Value(value);
    } else {
      out_[key] = Value(value);
    }
  }
  nlohmann::ordered_json out_ = nlohmann::ordered_json::object();
};

// Markdown wrapped at 120 code points, later lines indented as a list item's
std::string WrapItem(const std::string& text);

// ---------------------------------------------------------------- documentation
// One markdown list item per key: its default, what is allowed and what it is
class DocWriter {
 public:
  template <class S>
  static std::string Document(const std::string& prefix, const S& s) {
    std::map<std::type_index, std::string> seen;
    return Document(prefix, s, &seen);
  }

  template <class T>
  void Field(const char* key, T& value, const char* doc) {
    Row(key, value, core::Any(), doc, false);
  }
  template <class T>
  void Field(const char* key, T& value, core::Range r, const char* doc) {
    Row(key, value, r, doc, false);
  }
  template <class T>
  void Required(const char* key, T& value, const char* doc) {
    Row(key, value, core::Any(), doc, true);
  }
  template <class T>
  void Required(const char* key, T& value, core::Range r, const char* doc) {
    Row(key, value, r, doc, true);
  }
  template <class E>
  void Enum(const char* key, E& value, std::initializer_list<std::pair<E, const char*>> names, const char* doc) {
    std::string allowed, def;
    for (const auto& [e, name] : names) {
      allowed += (allowed.empty() ? "" : ", ") + std::string(name);
      if (e == value) def = name;
    }
    Line(Key(key), "`" + def + "`", allowed, doc);
  }
  void Path(const char* key, std::string&, const char* doc) { Line(Key(key), "required", "a file path", doc); }

 private:
  DocWriter(std::string prefix, std::map<std::type_index, std::string>* seen)
      : prefix_(std::move(prefix)), seen_(seen) {}
  template <class S>
  static std::string Document(const std::string& prefix, const S& s, std::map<std::type_index, std::string>* seen) {
    DocWriter w(prefix, seen);
    S copy = s;
    copy.Fields(w);
    return w.out_.str();
  }
  std::string Key(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  // one list item: `- `key` (default D; allowed): what`, wrapped at kDocColumns
  void Line(const std::string& key, const std::string& def, const std::string& allowed, const std::string& doc) {
    std::string facts = def == "required" ? def : def.empty() ? "" : "default " + def;
    if (!allowed.empty()) facts += (facts.empty() ? "" : "; ") + (allowed == "section" ? "a section" : allowed);
    out_ << WrapItem("- `" + key + "`" + (facts.empty() ? "" : " (" + facts + ")") + ": " + doc);
  }
  template <class T>
  void Row(const char* key, const T& value, core::Range r, const char* doc, bool required) {
    if constexpr (IsOptional<T>::value) {
      using Inner = typename T::value_type;
      if constexpr (HasFields<Inner>::value || IsVariant<Inner>::value) {
        Row(key, value ? *value : Inner{}, r, doc, false);
      } else {
        Line(Key(key), value ? "`" + JsonWriter::Value(*value).dump() + "`" : "none", r.Describe(), doc);
      }
    } else if constexpr (HasFields<T>::value) {
      Line(Key(key), "", "section", doc);
      out_ << Document(Key(key), value, seen_);
    } else if constexpr (IsStructList<T>::value) {
      Line(Key(key), "`[]`", "list of maps", doc);
      out_ << Document(Key(key) + "[]", typename T::value_type{}, seen_);
    } else if constexpr (IsVariant<T>::value) {
      DocumentVariant(key, value, doc);
    } else {
      const std::string def = required ? "required" : "`" + JsonWriter::Value(value).dump() + "`";
      Line(Key(key), def, r.Describe(), doc);
    }
  }
  // the alternatives of a tagged type are listed where it first appears
  template <class... Ts>
  void DocumentVariant(const char* key, const std::variant<Ts...>& value, const char* doc) {
    using Variant = std::variant<Ts...>;
    const std::string def =
        std::visit([](const auto& alt) { return std::string(std::decay_t<decltype(alt)>::kName); }, value);
    const std::string tag_key = Key(key) + "." + TagKey<Variant>();
    const auto first = seen_->find(std::type_index(typeid(Variant)));
    if (first != seen_->end()) {
      Line(tag_key, "`" + def + "`", TagNames(static_cast<Variant*>(nullptr)),
           std::string(doc) + "; keys as for `" + first->second + "`");
      return;
    }
    (*seen_)[std::type_index(typeid(Variant))] = Key(key);
    Line(tag_key, "`" + def + "`", TagNames(static_cast<Variant*>(nullptr)), doc);
    ((out_ << Document(Key(key) + " (" + TagKey<Variant>() + ": " + Ts::kName + ")", Ts{}, seen_)), ...);
  }

  std::string prefix_;
  std::map<std::type_index, std::string>* seen_;
  std::ostringstream out_;
};

}  // namespace twin::engine
