#include "arguments.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/errors.hpp"

namespace nlos::cli {

Arguments::Arguments(std::vector<FlagSpec> specs, const std::vector<std::string>& args)
    : specs_(std::move(specs)) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      help_ = true;
      continue;
    }
    if (a.rfind("--", 0) != 0 || a.size() == 2) {
      positional_.push_back(a);
      continue;
    }
    std::string name = a.substr(2), value;
    const auto eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const FlagSpec& s = spec(name);
    if (values_.count(name) && !s.repeatable) throw InputError("--" + name + " is given twice");
    if (s.value_name.empty()) {
      if (inline_value) throw InputError("--" + name + " takes no value");
      value = "1";
    } else if (!inline_value) {
      if (i + 1 >= args.size()) throw InputError("--" + name + " needs a value (" + s.value_name + ")");
      value = args[++i];
    }
    values_[name].push_back(value);
  }
}

const FlagSpec& Arguments::spec(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return s;
  throw InputError("unknown flag --" + name + " (see --help)");
}

bool Arguments::flag(const std::string& name) const {
  spec(name);
  return values_.count(name) > 0;
}

std::optional<std::string> Arguments::text(const std::string& name) const {
  spec(name);
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Arguments::all(const std::string& name) const {
  spec(name);
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

std::optional<double> Arguments::number(const std::string& name) const {
  const auto t = text(name);
  if (!t) return std::nullopt;
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(*t, &used);
  } catch (...) {
    used = 0;
  }
  if (used != t->size() || !std::isfinite(v)) throw InputError("--" + name + " expects a number, got '" + *t + "'");
  return v;
}

std::optional<int> Arguments::integer(const std::string& name) const {
  const auto t = text(name);
  if (!t) return std::nullopt;
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(*t, &used);
  } catch (...) {
    used = 0;
  }
  if (used != t->size() || v < -(1L << 30) || v > (1L << 30))
    throw InputError("--" + name + " expects an integer, got '" + *t + "'");
  return static_cast<int>(v);
}

namespace {
std::string bound_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

std::optional<double> Arguments::number_above(const std::string& name, double low) const {
  const auto v = number(name);
  if (v && !(*v > low)) throw InputError("--" + name + " must be > " + bound_text(low));
  return v;
}

std::optional<double> Arguments::number_at_least(const std::string& name, double low) const {
  const auto v = number(name);
  if (v && !(*v >= low)) throw InputError("--" + name + " must be >= " + bound_text(low));
  return v;
}

std::optional<int> Arguments::integer_at_least(const std::string& name, int low) const {
  const auto v = integer(name);
  if (v && *v < low) throw InputError("--" + name + " must be >= " + std::to_string(low));
  return v;
}

std::optional<int> Arguments::integer_between(const std::string& name, int low, int high) const {
  const auto v = integer_at_least(name, low);
  if (v && *v > high) throw InputError("--" + name + " must be at most " + std::to_string(high));
  return v;
}

std::optional<Arguments> Arguments::for_program(const std::string& usage, std::vector<FlagSpec> specs, int argc,
                                                char** argv, std::size_t max_positional) {
  const std::string help = describe(specs);
  Arguments a(std::move(specs), std::vector<std::string>(argv + 1, argv + argc));
  if (a.help_requested()) {
    std::printf("%s\n\nFlags:\n%s", usage.c_str(), help.c_str());
    return std::nullopt;
  }
  if (a.positional().size() > max_positional)
    throw InputError("unexpected argument '" + a.positional()[max_positional] + "' (see --help)");
  return a;
}

std::string Arguments::describe(const std::vector<FlagSpec>& specs) {
  std::ostringstream out;
  for (const auto& s : specs) {
    std::string left = "  --";
    left.append(s.name);
    if (!s.value_name.empty()) left.append(" ").append(s.value_name);
    out << left;
    if (left.size() < 28) out << std::string(28 - left.size(), ' ');
    else out << "\n" << std::string(28, ' ');
    out << s.help << "\n";
  }
  return out.str();
}

}  // namespace nlos::cli
