// The exact text of a configuration struct (one with a field list, fields.h): every
// field's key and value in the list's order, numbers exactly (doubles in C's
// hexadecimal %a), so that two structs of one type with equal texts are equal field
// by field. It keys caches of things made from a configuration (camera_sensor.h:
// the camera's optics and renderer); a field type it does not know is a compile error,
// not a field left out of the key.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "engine/core/fields.h"

namespace twin::core {

class FieldText {
 public:
  template <class S>
  static std::string Of(const S& s) {
    FieldText t;
    S copy = s;
    copy.Fields(t);
    return t.out_;
  }

  // the value alone: its range and description (the other arguments) are not the value
  template <class T, class... RangeAndDoc>
  void Field(const char* key, T& value, RangeAndDoc&&...) {
    Put(key, value);
  }
  template <class T, class... RangeAndDoc>
  void Required(const char* key, T& value, RangeAndDoc&&...) {
    Put(key, value);
  }
  template <class E>
  void Enum(const char* key, E& value, std::initializer_list<std::pair<E, const char*>>, const char*) {
    Put(key, static_cast<long long>(value));
  }
  void Path(const char* key, std::string& value, const char*) { Put(key, value); }

 private:
  template <class T, class = void>
  struct HasFields : std::false_type {};
  template <class T>
  struct HasFields<T, std::void_t<decltype(std::declval<T&>().Fields(std::declval<FieldText&>()))>> : std::true_type {};

  template <class T>
  void Put(const char* key, const T& value) {
    out_ += key;
    out_ += '=';
    Append(value);
    out_ += ';';
  }

  void Append(double v) {
    char s[40];
    std::snprintf(s, sizeof s, "%a", v);
    out_ += s;
  }
  void Append(bool v) { out_ += v ? "true" : "false"; }
  void Append(int v) { out_ += std::to_string(v); }
  void Append(long long v) { out_ += std::to_string(v); }
  void Append(std::uint64_t v) { out_ += std::to_string(v); }
  void Append(const std::string& v) {
    // its length first: no string can end early inside another
    out_ += std::to_string(v.size()) + ':' + v;
  }
  template <class T>
  void Append(const std::optional<T>& v) {
    if (!v) {
      out_ += "none";
      return;
    }
    out_ += "some(";
    Append(*v);
    out_ += ')';
  }
  template <class T>
  void Append(const std::vector<T>& v) {
    out_ += '[' + std::to_string(v.size()) + ':';
    for (const T& x : v) Append(x), out_ += ',';
    out_ += ']';
  }
  template <class T, std::size_t N>
  void Append(const std::array<T, N>& v) {
    out_ += '[';
    for (const T& x : v) Append(x), out_ += ',';
    out_ += ']';
  }
  template <class... Ts>
  void Append(const std::variant<Ts...>& v) {
    out_ += std::to_string(v.index()) + '(';
    std::visit([this](const auto& alt) { Append(alt); }, v);
    out_ += ')';
  }
  template <class S, std::enable_if_t<HasFields<S>::value, int> = 0>
  void Append(const S& s) {
    out_ += '{' + Of(s) + '}';
  }

  std::string out_;
};

}  // namespace twin::core
