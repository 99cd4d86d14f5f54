#include "substitute.hpp"

#include <algorithm>
#include <memory>
#include <set>
#include <sstream>

#include "tandem/core/state.hpp"
#include "tandem/model/document.hpp"

namespace tandem::testing::detail {

namespace {

/// "10 s", "0.5 s".
std::string seconds_text(Duration d) {
  std::ostringstream out;
  out << std::chrono::duration<double>(d).count() << " s";
  return out.str();
}

std::string ordinal(std::size_t n) {
  const std::size_t mod100 = n % 100;
  const char* suffix = (mod100 >= 11 && mod100 <= 13) ? "th"
                       : n % 10 == 1                  ? "st"
                       : n % 10 == 2                  ? "nd"
                       : n % 10 == 3                  ? "rd"
                                                      : "th";
  return std::to_string(n) + suffix;
}

/// Returns the outcome of its current entry once the entry's time has passed, after writing the
/// entry's outputs. Entered again, it takes the next entry; the last one repeats.
class SubstituteState final : public State {
public:
  SubstituteState(std::shared_ptr<const std::vector<SubstituteEntry>> entries, std::string replaced,
                  std::vector<std::string> input_keys, std::shared_ptr<Waiting> waiting)
      : entries_(std::move(entries)),
        replaced_(std::move(replaced)),
        input_keys_(std::move(input_keys)),
        waiting_(std::move(waiting)) {}

  void on_enter(Context& ctx) override {
    ++entered_;
    current_ = &(*entries_)[std::min(entered_, entries_->size()) - 1];
    if (current_->outcome) {
      waiting_->erase(ctx.path());
    } else {
      waiting_->insert(ctx.path());
    }
    deadline_ = ctx.now() + current_->after;
    paused_ = false;
    std::string message = "substitute for " + replaced_ + ", entered the " + ordinal(entered_) + " time: ";
    if (current_->outcome) {
      message += "returns '" + *current_->outcome + "'";
      if (current_->after > Duration::zero()) message += " after " + seconds_text(current_->after);
    } else {
      message += "returns nothing, the operator decides";
    }
    if (!input_keys_.empty()) {
      Value inputs = Value::object();
      for (const auto& key : input_keys_) {
        const Value* v = ctx.find(key);
        inputs[key] = v ? *v : Value(nullptr);
      }
      message += "; inputs " + inputs.dump();
    }
    ctx.log(Severity::debug, message);
  }

  [[nodiscard]] Outcome execute(Context& ctx) override {
    if (!current_ || !current_->outcome || paused_ || ctx.now() < deadline_) return Outcome::none();
    for (const auto& o : current_->outputs) ctx.set(o.name, o.value);
    return ctx.outcome(*current_->outcome);
  }

  void on_exit(Context& ctx) override { waiting_->erase(ctx.path()); }
  void on_stop(Context& ctx) override { waiting_->erase(ctx.path()); }

  void on_pause(Context& ctx) override {
    paused_at_ = ctx.now();
    paused_ = true;
  }
  void on_resume(Context& ctx) override {
    if (paused_) deadline_ += ctx.now() - paused_at_;
    paused_ = false;
  }

private:
  std::shared_ptr<const std::vector<SubstituteEntry>> entries_;
  std::string replaced_;
  std::vector<std::string> input_keys_;
  std::shared_ptr<Waiting> waiting_;
  std::size_t entered_ = 0;
  const SubstituteEntry* current_ = nullptr;
  Time deadline_{};
  Time paused_at_{};
  bool paused_ = false;
};

std::string list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

class Substitution {
public:
  Substitution(const std::vector<Substitute>& substitutes, const std::string& file, std::vector<bool>& used,
               std::shared_ptr<Waiting> waiting)
      : substitutes_(substitutes), file_(file), used_(used), waiting_(std::move(waiting)) {
    for (const auto& s : substitutes_)
      entries_.push_back(std::make_shared<const std::vector<SubstituteEntry>>(s.entries));
  }

  void walk(Container& container, const std::string& path) {
    for (std::size_t i = 0; i < container.size(); ++i) {
      Node& node = container.child(i);
      const std::string child = model::child_path(path, node.name());
      const std::size_t index = match(node, child);
      if (index < substitutes_.size()) {
        used_[index] = true;
        if (fits(node, child, substitutes_[index])) (void)container.replace_child(i, replacement(node, index, child));
      } else if (node.is_container()) {
        walk(static_cast<Container&>(node), child);
      }
    }
  }

  std::vector<Diagnostic> diagnostics;

private:
  [[nodiscard]] std::size_t match(const Node& node, const std::string& path) const {
    for (std::size_t i = 0; i < substitutes_.size(); ++i) {
      if (substitutes_[i].path == path) return i;
    }
    if (node.is_container()) return substitutes_.size();
    const std::string& implementation = static_cast<const Leaf&>(node).implementation().name;
    for (std::size_t i = 0; i < substitutes_.size(); ++i) {
      if (!substitutes_[i].implementation.empty() && substitutes_[i].implementation == implementation) return i;
    }
    return substitutes_.size();
  }

  /// Whether every entry's outcome and outputs exist on `node`; reports what does not.
  bool fits(const Node& node, const std::string& path, const Substitute& s) {
    bool ok = true;
    for (const auto& e : s.entries) {
      if (e.outcome && !node.outcome_index(*e.outcome)) {
        report(e.where, "the substitute for " + path + " returns '" + *e.outcome + "', which " + path +
                            " does not have (its outcomes: " + list(node.outcomes()) + ")");
        ok = false;
      }
      for (const auto& o : e.outputs) {
        const auto& keys = node.output_keys();
        if (std::find(keys.begin(), keys.end(), o.name) == keys.end()) {
          report(o.where, "the substitute for " + path + " writes '" + o.name + "', which is not an output key of " +
                              path + " (its output keys: " + list(keys) + ")");
          ok = false;
        }
      }
    }
    return ok;
  }

  void report(Location where, std::string message) {
    // A substitute by implementation may replace several states: say each mistake once.
    if (!said_.insert(std::to_string(where.line) + ":" + std::to_string(where.column) + " " + message).second) {
      return;
    }
    diagnostics.push_back({Severity::error, "substitute-mismatch", std::move(message), {}, file_, where});
  }

  [[nodiscard]] std::unique_ptr<Node> replacement(const Node& node, std::size_t index, const std::string& path) const {
    auto implementation = std::make_shared<Implementation>();
    implementation->name =
        node.is_container() ? std::string("Substitute") : static_cast<const Leaf&>(node).implementation().name;
    implementation->origin = "substitute in " + file_;
    implementation->spec.description = "returns the outcomes and outputs a test file scripts";
    implementation->spec.outcomes = node.outcomes();
    for (const auto& k : node.input_keys()) implementation->spec.input_keys.push_back({k, ""});
    for (const auto& k : node.output_keys()) implementation->spec.output_keys.push_back({k, ""});
    const std::string who =
        node.is_container() ? "container " + path : static_cast<const Leaf&>(node).implementation().name;
    implementation->create = [entries = entries_[index], who, inputs = node.input_keys(),
                              waiting = waiting_](const Parameters&) {
      return std::make_unique<SubstituteState>(entries, who, inputs, waiting);
    };
    auto leaf = std::make_unique<Leaf>(std::move(implementation), Parameters{});
    std::vector<std::optional<Autonomy>> autonomy;
    for (std::size_t i = 0; i < node.outcomes().size(); ++i) autonomy.push_back(node.required_autonomy(i));
    leaf->configure(node.name(), std::move(autonomy), node.remapping(), node.period());
    return leaf;
  }

  const std::vector<Substitute>& substitutes_;
  const std::string& file_;
  std::vector<bool>& used_;
  std::vector<std::shared_ptr<const std::vector<SubstituteEntry>>> entries_;
  std::shared_ptr<Waiting> waiting_;
  std::set<std::string> said_;
};

void collect(const Container& container, const std::string& path, std::vector<std::string>& out) {
  for (std::size_t i = 0; i < container.size(); ++i) {
    const Node& node = container.child(i);
    const std::string child = model::child_path(path, node.name());
    out.push_back(child);
    if (node.is_container()) collect(static_cast<const Container&>(node), child, out);
  }
}

}  // namespace

std::vector<Diagnostic> apply_substitutes(Container& root, const std::vector<Substitute>& substitutes,
                                          const std::string& file, std::vector<bool>& used,
                                          const std::shared_ptr<Waiting>& waiting) {
  used.assign(substitutes.size(), false);
  Substitution s(substitutes, file, used, waiting);
  s.walk(root, "/");
  return std::move(s.diagnostics);
}

std::vector<std::string> state_paths(const Container& root) {
  std::vector<std::string> out;
  collect(root, "/", out);
  return out;
}

}  // namespace tandem::testing::detail
