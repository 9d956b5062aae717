// A small ordered JSON value, enough for report.json: objects keep insertion order so that a
// report reads top-down in the order the pipeline ran. What dump() writes, parse_json
// (json_reader.hpp) reads back, and the accessors below read.
#pragma once

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

namespace nlos {

class Json {
 public:
  using Object = std::vector<std::pair<std::string, Json>>;
  using Array = std::vector<Json>;

  Json() : value_(nullptr) {}
  Json(std::nullptr_t) : value_(nullptr) {}
  Json(bool b) : value_(b) {}
  Json(int v) : value_(static_cast<double>(v)) {}
  Json(long v) : value_(static_cast<double>(v)) {}
  Json(long long v) : value_(static_cast<double>(v)) {}
  Json(unsigned long v) : value_(static_cast<double>(v)) {}
  Json(unsigned long long v) : value_(static_cast<double>(v)) {}
  Json(double v) : value_(v) {}
  Json(const char* s) : value_(std::string(s)) {}
  Json(std::string s) : value_(std::move(s)) {}
  Json(Array a) : value_(std::move(a)) {}
  Json(Object o) : value_(std::move(o)) {}

  static Json object() { return Json(Object{}); }
  static Json array() { return Json(Array{}); }

  // Object member access: appends the key if missing.
  Json& operator[](const std::string& key) {
    Object& obj = std::get<Object>(value_);
    for (auto& [k, v] : obj)
      if (k == key) return v;
    obj.emplace_back(std::piecewise_construct, std::forward_as_tuple(key), std::forward_as_tuple());
    return obj.back().second;
  }
  void push_back(Json v) { std::get<Array>(value_).push_back(std::move(v)); }

  // Reading: each accessor returns nullptr when the value is of another kind (or the key is
  // missing), so that a reader can name what it expected.
  const Json* find(const std::string& key) const {
    if (const Object* obj = std::get_if<Object>(&value_))
      for (const auto& [k, v] : *obj)
        if (k == key) return &v;
    return nullptr;
  }
  const Array* items() const { return std::get_if<Array>(&value_); }
  const double* number() const { return std::get_if<double>(&value_); }
  const bool* boolean() const { return std::get_if<bool>(&value_); }
  const std::string* text() const { return std::get_if<std::string>(&value_); }

  std::string dump(int indent = 2) const {
    std::ostringstream out;
    write(out, indent, 0);
    out << "\n";
    return out.str();
  }

 private:
  static void write_string(std::ostringstream& out, const std::string& s) {
    out << '"';
    for (char c : s) {
      switch (c) {
        case '"': out << "\\\""; break;
        case '\\': out << "\\\\"; break;
        case '\n': out << "\\n"; break;
        case '\t': out << "\\t"; break;
        case '\r': out << "\\r"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out << buf;
          } else {
            out << c;
          }
      }
    }
    out << '"';
  }

  void write(std::ostringstream& out, int indent, int depth) const {
    const std::string pad(static_cast<std::size_t>(indent) * (depth + 1), ' ');
    const std::string pad_close(static_cast<std::size_t>(indent) * depth, ' ');
    if (std::holds_alternative<std::nullptr_t>(value_)) {
      out << "null";
    } else if (const bool* b = std::get_if<bool>(&value_)) {
      out << (*b ? "true" : "false");
    } else if (const double* d = std::get_if<double>(&value_)) {
      if (!std::isfinite(*d)) {
        out << "null";  // JSON has no NaN/Inf
      } else if (*d == std::floor(*d) && std::abs(*d) < 1e15) {
        out << static_cast<long long>(*d);
      } else {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.10g", *d);
        out << buf;
      }
    } else if (const std::string* s = std::get_if<std::string>(&value_)) {
      write_string(out, *s);
    } else if (const Array* a = std::get_if<Array>(&value_)) {
      if (a->empty()) { out << "[]"; return; }
      out << "[\n";
      for (std::size_t i = 0; i < a->size(); ++i) {
        out << pad;
        (*a)[i].write(out, indent, depth + 1);
        out << (i + 1 < a->size() ? ",\n" : "\n");
      }
      out << pad_close << "]";
    } else if (const Object* o = std::get_if<Object>(&value_)) {
      if (o->empty()) { out << "{}"; return; }
      out << "{\n";
      for (std::size_t i = 0; i < o->size(); ++i) {
        out << pad;
        write_string(out, (*o)[i].first);
        out << ": ";
        (*o)[i].second.write(out, indent, depth + 1);
        out << (i + 1 < o->size() ? ",\n" : "\n");
      }
      out << pad_close << "}";
    }
  }

  std::variant<std::nullptr_t, bool, double, std::string, Array, Object> value_;
};

// Writes `json` to `path` (callers pass a staged path of an OutputFolder); throws
// std::runtime_error naming the file if the write fails.
inline void write_json_file(const std::string& path, const Json& json) {
  std::ofstream f(path);
  f << json.dump();
  f.flush();
  if (!f) throw std::runtime_error(path + ": cannot write (disk full?)");
}

}  // namespace nlos
