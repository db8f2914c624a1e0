#include <launch/table.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace msk::launch {
namespace {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\', out += static_cast<char>(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

std::string or_dash(const std::string& s) { return s.empty() ? "-" : s; }

const Row* find_row(const std::vector<Row>& rows, const std::string& service) {
  for (const auto& r : rows)
    if (r.service == service) return &r;
  return nullptr;
}

std::optional<int64_t> field_of(const Row& r, const std::string& field) {
  if (field == "frames_in") return static_cast<int64_t>(r.frames_in);
  if (field == "frames_out") return static_cast<int64_t>(r.frames_out);
  if (field == "frames_dropped") return static_cast<int64_t>(r.frames_dropped);
  if (field == "frames_missed") return static_cast<int64_t>(r.frames_missed);
  if (field == "last_frame") return static_cast<int64_t>(r.last_frame);
  if (field == "bad_samples") return static_cast<int64_t>(r.bad_samples);
  if (field == "model_revision") return r.model_revision;
  if (field == "restarts") return r.restarts;
  if (field == "pid") return r.pid;
  if (field == "last_exit") return r.last_exit;
  return std::nullopt;
}

bool known_field(const std::string& field) { return field_of(Row{}, field).has_value(); }

// The named word of a row: its service state, process state or failover role.
const std::string& word_of(const Row& r, const std::string& field) {
  return field == "state" ? r.state : field == "process" ? r.process : r.role;
}

// The message and then each figure as `name value unit`.
std::string with_figures(const Row& r) {
  std::string out = r.message;
  for (const auto& f : r.figures) {
    char value[32];
    std::snprintf(value, sizeof value, "%.6g", f.value);
    out += (out.empty() ? "" : "; ") + f.name + " " + value + (f.unit.empty() ? "" : " " + f.unit);
  }
  return out;
}

// JSON has no NaN or infinity: such a figure is null.
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

std::string figures_json(const std::vector<Figure>& figures) {
  std::ostringstream out;
  out << '[';
  for (size_t i = 0; i < figures.size(); ++i)
    out << (i ? "," : "") << "{\"name\":" << json_string(figures[i].name)
        << ",\"value\":" << json_number(figures[i].value) << ",\"unit\":" << json_string(figures[i].unit) << '}';
  out << ']';
  return out.str();
}

}  // namespace

std::string format_table(const std::vector<Row>& rows) {
  std::vector<std::vector<std::string>> cells{{"SERVICE", "HOST", "PROCESS", "STATE", "PID", "IN", "OUT", "DROPPED",
                                               "MISSED", "BAD", "LATENCY", "RESTARTS", "MESSAGE"}};
  for (const auto& r : rows) {
    char latency[32];
    std::snprintf(latency, sizeof latency, "%.2f ms", r.latency_ms);
    cells.push_back({r.service, r.host, or_dash(r.process), or_dash(r.state), r.pid ? std::to_string(r.pid) : "-",
                     std::to_string(r.frames_in), std::to_string(r.frames_out), std::to_string(r.frames_dropped),
                     std::to_string(r.frames_missed), std::to_string(r.bad_samples), latency,
                     std::to_string(r.restarts), with_figures(r)});
  }
  std::vector<size_t> width(cells.front().size(), 0);
  for (const auto& line : cells)
    for (size_t c = 0; c + 1 < line.size(); ++c) width[c] = std::max(width[c], line[c].size());
  std::string out;
  for (const auto& line : cells) {
    for (size_t c = 0; c < line.size(); ++c) {
      out += line[c];
      if (c + 1 < line.size()) out += std::string(width[c] - line[c].size() + 2, ' ');
    }
    out += '\n';
  }
  return out;
}

std::string format_json(const std::vector<Row>& rows) {
  std::ostringstream out;
  for (const auto& r : rows)
    out << "{\"service\":" << json_string(r.service) << ",\"host\":" << json_string(r.host)
        << ",\"process\":" << json_string(r.process) << ",\"state\":" << json_string(r.state) << ",\"pid\":" << r.pid
        << ",\"frames_in\":" << r.frames_in << ",\"frames_out\":" << r.frames_out
        << ",\"frames_dropped\":" << r.frames_dropped << ",\"frames_missed\":" << r.frames_missed
        << ",\"last_frame\":" << r.last_frame << ",\"role\":" << json_string(r.role)
        << ",\"bad_samples\":" << r.bad_samples << ",\"model_revision\":" << r.model_revision
        << ",\"latency_ms\":" << r.latency_ms << ",\"restarts\":" << r.restarts << ",\"last_exit\":" << r.last_exit
        << ",\"message\":" << json_string(r.message) << ",\"figures\":" << figures_json(r.figures) << "}\n";
  return out.str();
}

Condition::Condition(const std::string& text) : text_(text) {
  static const std::regex whole(R"(^\s*([^<>=!]+?)\s*(>=|<=|==|!=|>|<|=)\s*([^<>=!]+?)\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, whole))
    throw std::invalid_argument("condition '" + text + "': expected TERM OP TERM (OP one of >= > == != <= <)");
  op_ = m[2] == "=" ? "==" : m[2].str();
  static const std::regex state(R"(^([A-Za-z0-9][A-Za-z0-9_.-]*)\.(state|process|role)$)");
  std::smatch s;
  const std::string lhs = m[1], rhs = m[3];
  if (std::regex_match(lhs, s, state)) {
    if (op_ != "==" && op_ != "!=")
      throw std::invalid_argument("condition '" + text + "': a state is compared with == or !=");
    state_service_ = s[1], state_field_ = s[2], state_value_ = rhs;
    return;
  }
  left_ = parse_side(lhs);
  right_ = parse_side(rhs);
}

Condition::Term Condition::parse_term(const std::string& term) const {
  static const std::regex field(R"(^([A-Za-z0-9][A-Za-z0-9_.-]*)\.([a-z_]+)$)");
  Term out;
  std::stringstream in(term);
  for (std::string f; std::getline(in, f, '*');) {
    f.erase(0, f.find_first_not_of(" \t"));
    f.erase(f.find_last_not_of(" \t") + 1);
    int64_t value = 0;
    const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), value);
    std::smatch m;
    if (!f.empty() && ec == std::errc() && end == f.data() + f.size()) {
      out.factor *= value;
    } else if (std::regex_match(f, m, field) && known_field(m[2]) && out.service.empty()) {
      out.service = m[1], out.field = m[2];
    } else {
      throw std::invalid_argument("condition '" + text_ + "': '" + f +
                                  "' is neither an integer nor service.field (frames_in, frames_out, frames_dropped, "
                                  "frames_missed, last_frame, bad_samples, model_revision, restarts, pid, last_exit; "
                                  "one field per product)");
    }
  }
  return out;
}

std::vector<Condition::Term> Condition::parse_side(const std::string& side) const {
  std::vector<Term> terms;
  std::stringstream in(side);
  for (std::string t; std::getline(in, t, '+');) terms.push_back(parse_term(t));
  if (terms.empty()) throw std::invalid_argument("condition '" + text_ + "': an empty side");
  return terms;
}

std::optional<int64_t> Condition::sum(const std::vector<Term>& side, const std::vector<Row>& rows) const {
  int64_t total = 0;
  for (const auto& t : side) {
    if (t.service.empty()) {
      total += t.factor;
      continue;
    }
    const Row* r = find_row(rows, t.service);
    if (!r) return std::nullopt;
    total += *field_of(*r, t.field) * t.factor;
  }
  return total;
}

bool Condition::holds(const std::vector<Row>& rows) const {
  if (!state_service_.empty()) {
    const Row* r = find_row(rows, state_service_);
    if (!r) return false;
    const bool equal = word_of(*r, state_field_) == state_value_;
    return op_ == "==" ? equal : !equal;
  }
  const auto a = sum(left_, rows), b = sum(right_, rows);
  if (!a || !b) return false;
  if (op_ == ">=") return *a >= *b;
  if (op_ == ">") return *a > *b;
  if (op_ == "==") return *a == *b;
  if (op_ == "!=") return *a != *b;
  if (op_ == "<=") return *a <= *b;
  return *a < *b;
}

std::string Condition::explain(const std::vector<Row>& rows) const {
  if (!state_service_.empty()) {
    const Row* r = find_row(rows, state_service_);
    return text_ + ": " + (r ? or_dash(word_of(*r, state_field_)) : "no such service yet");
  }
  const auto a = sum(left_, rows), b = sum(right_, rows);
  auto show = [](const std::optional<int64_t>& v) { return v ? std::to_string(*v) : std::string("?"); };
  return text_ + ": " + show(a) + " " + op_ + " " + show(b);
}

}  // namespace msk::launch
