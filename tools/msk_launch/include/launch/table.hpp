#pragma once
/// \file The rows msk-launch shows (one per service instance: the supervisor's view joined
/// with the service's own status), as a text table and as JSON lines, and the conditions
/// `msk-launch wait` waits for.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace msk::launch {

/// One figure a service reports of its newest frame (wire::StatusFigure).
struct Figure {
  std::string name;
  double value = 0;
  std::string unit;
};

/// One service instance.
struct Row {
  std::string service, host;
  std::string process;  ///< the supervisor's state ("ready", "backoff", ...); empty: not supervised here
  std::string state;    ///< the service's own state ("starting", "ready", ...); empty: no status yet
  int pid = 0;
  uint64_t frames_in = 0, frames_out = 0, frames_dropped = 0, bad_samples = 0;
  uint64_t frames_missed = 0, last_frame = 0;
  std::string role;  ///< failover replicas: primary, standby, taking over
  uint32_t model_revision = 0;
  double latency_ms = 0;
  uint32_t restarts = 0;
  int last_exit = -1;
  std::string message;
  std::vector<Figure> figures;  ///< of frame last_frame
};

/// The rows as an aligned text table with a header line; a row's figures follow its message
/// as `name value unit`.
std::string format_table(const std::vector<Row>& rows);
/// One JSON object per row and line.
std::string format_json(const std::vector<Row>& rows);

/// A condition on the rows: `SUM OP SUM`, each SUM of terms `service.field`, integers and
/// their products with integers (`fibres.frames_out+fibres.frames_dropped>=wrapping.frames_in*3`),
/// or `service.state==NAME`
/// / `service.process==NAME` / `service.role==NAME`. Fields: frames_in, frames_out,
/// frames_dropped, frames_missed, last_frame, bad_samples, model_revision, restarts, pid,
/// last_exit. Operators: >= > == != <= <.
class Condition {
 public:
  /// \throws std::invalid_argument naming the text and what is wrong with it.
  explicit Condition(const std::string& text);
  /// Whether it holds for `rows`; false while a service it names has no row.
  bool holds(const std::vector<Row>& rows) const;
  /// The values of both sides for `rows`, for a message ("12 >= 240").
  std::string explain(const std::vector<Row>& rows) const;
  const std::string& text() const noexcept { return text_; }

 private:
  struct Term {
    std::string service, field;  ///< empty service: a constant
    int64_t factor = 1;          ///< the constant, or what the field is multiplied by
  };
  std::optional<int64_t> sum(const std::vector<Term>& side, const std::vector<Row>& rows) const;
  std::vector<Term> parse_side(const std::string& side) const;
  Term parse_term(const std::string& term) const;

  std::string text_, op_;
  std::vector<Term> left_, right_;
  std::string state_service_, state_field_, state_value_;  ///< a state condition
};

}  // namespace msk::launch
