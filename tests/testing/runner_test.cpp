// The runner: passing tests, failing tests and what their reports say, scripted operators,
// substitutes, switches, invalid tests, determinism, and the JUnit report.

#include <gtest/gtest.h>

#include "testing_support.hpp"

namespace tandem::testing {
namespace {

using support::differences;
using support::document;
using support::located;
using support::run_file;
using support::Scratch;

/// A scratch directory with the Greeter document (support::document) in it.
struct Greeter : Scratch {
  Greeter() { write("greeter.yaml", document()); }
};

std::string lines_of(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

TEST(Runner, AStateTestPassesAndKeepsEveryEvent) {
  const Scratch dir;
  const TestResult r = run_file(dir, "wait.test.yaml", R"(format: 1
run: {state: Wait}
parameters: {seconds: 1.5}
expect:
  outcome: done
  events: [entered /Wait, {event: finished, outcome: done, at: 1.5}]
)");
  EXPECT_EQ(r.verdict, Verdict::passed) << format_result(r);
  EXPECT_TRUE(r.passed());
  EXPECT_EQ(r.name, "wait");
  EXPECT_EQ(r.status, BehaviorStatus::finished);
  EXPECT_EQ(r.outcome, "done");
  EXPECT_EQ(r.ended, std::chrono::milliseconds(1500));
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.front().line, "started Wait");
  EXPECT_EQ(r.events.back().line, "finished done");
  EXPECT_EQ(event_line(r.events.back()), "     1.500 s  finished done");
}

TEST(Runner, ATenMinuteMissionTicksOnSimulatedTime) {
  const Scratch dir;
  const TestResult r = run_file(dir, "long.test.yaml", R"(format: 1
run: {state: Wait}
parameters: {seconds: 600}
expect: {outcome: done}
)");
  ASSERT_TRUE(r.passed()) << format_result(r);
  EXPECT_EQ(r.ended, std::chrono::minutes(10));
  // Ticked at 10 Hz for ten minutes: every tick ran, none was skipped or added.
  EXPECT_EQ(r.ticks, 6001u);
}

TEST(Runner, TheSameTestGivesTheSameEventsEveryTime) {
  const Greeter dir;
  const std::string test = R"(format: 1
run: {behavior: greeter.yaml}
operator:
  - {on: input /ask, after: 0.25, do: answer, value: 7}
expect: {outcome: done, outputs: {count: 7}}
)";
  const TestResult a = run_file(dir, "a.test.yaml", test);
  const TestResult b = run_file(dir, "b.test.yaml", test);
  ASSERT_TRUE(a.passed()) << format_result(a);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) EXPECT_EQ(event_line(a.events[i]), event_line(b.events[i]));
  EXPECT_EQ(a.ticks, b.ticks);
}

TEST(Runner, AWrongOutcomeSaysExpectedAndActualWithTheEventsBeforeIt) {
  const Greeter dir;
  const TestResult r = run_file(dir, "outcome.test.yaml", R"(format: 1
run: {behavior: greeter.yaml}
autonomy: full
operator:
  - {on: input /ask, do: answer, value: ~}
  - {on: requested /ask aborted, do: confirm}
expect:
  outcome: done
)");
  ASSERT_EQ(r.verdict, Verdict::failed);
  EXPECT_EQ(differences(r), (std::vector<std::string>{"outcome: expected 'done', got 'aborted' at 1.000 s"}));
  const Difference& d = r.differences.front();
  EXPECT_EQ(d.where.line, 8u);  // the line of 'outcome: done'
  EXPECT_EQ(d.where.column, 12u);
  ASSERT_FALSE(d.context.empty());
  EXPECT_EQ(d.context.back(), "       1.000 s  finished aborted");
  const std::string report = format_result(r);
  EXPECT_NE(report.find("FAIL  outcome  (" + (dir.path() / "outcome.test.yaml").string() + ", 1.000 s simulated)\n"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("outcome.test.yaml:8:12: outcome: expected 'done', got 'aborted' at 1.000 s\n"
                        "    events around it:\n"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("requested /ask aborted (requires full)"), std::string::npos) << report;
}

TEST(Runner, AWrongOutputNamesTheKeyAndBothValues) {
  const Greeter dir;
  const std::string script = "operator:\n  - {on: input /ask, do: answer, value: 7.25}\n";
  const TestResult exact = run_file(
      dir, "exact.test.yaml",
      "format: 1\nrun: {behavior: greeter.yaml}\n" + script + "expect: {outcome: done, outputs: {count: 7.2}}\n");
  EXPECT_EQ(differences(exact), (std::vector<std::string>{"output 'count': expected 7.2, got 7.25"}));
  const TestResult near = run_file(dir, "near.test.yaml",
                                   "format: 1\nrun: {behavior: greeter.yaml}\n" + script +
                                       "expect: {outcome: done, outputs: {count: 7.2}, tolerance: 0.05}\n");
  EXPECT_TRUE(near.passed()) << format_result(near);
  const TestResult far = run_file(dir, "far.test.yaml",
                                  "format: 1\nrun: {behavior: greeter.yaml}\n" + script +
                                      "expect: {outcome: done, outputs: {count: 7.2}, tolerance: 0.01}\n");
  EXPECT_EQ(differences(far), (std::vector<std::string>{"output 'count': expected 7.2 (within 0.01), got 7.25"}));
  const TestResult typed = run_file(
      dir, "typed.test.yaml",
      "format: 1\nrun: {behavior: greeter.yaml}\n" + script + "expect: {outcome: done, outputs: {count: '7.25'}}\n");
  EXPECT_EQ(differences(typed), (std::vector<std::string>{"output 'count': expected \"7.25\", got 7.25"}));
}

TEST(Runner, AMissingEventSaysAfterWhichEventTheSequenceWentAnotherWay) {
  const Greeter dir;
  const TestResult r = run_file(dir, "events.test.yaml", R"(format: 1
run: {behavior: greeter.yaml}
operator:
  - {on: input /ask, do: answer, value: 1}
expect:
  outcome: done
  events:
    - exited /wait done
    - log /greet Hello
    - finished done
)");
  ASSERT_EQ(r.verdict, Verdict::failed);
  EXPECT_EQ(differences(r),
            (std::vector<std::string>{"event 2 of 3: expected 'log /greet Hello' after 'exited /wait done' (1.000 s), "
                                      "got no such event after it (one came before it, at 0.000 s: 'log info /greet: "
                                      "Hello')"}));
  const Difference& d = r.differences.front();
  EXPECT_EQ(d.where.line, 9u);
  ASSERT_FALSE(d.context.empty());
  EXPECT_EQ(d.context.front(), ">      1.000 s  exited /wait done");  // the last event that matched, marked
}

TEST(Runner, AnEventPatternMatchesEveryFieldItGives) {
  const Greeter dir;
  const auto run = [&](const std::string& pattern) {
    return run_file(dir, "p.test.yaml",
                    "format: 1\nrun: {behavior: greeter.yaml}\noperator:\n  - {on: input /ask, do: answer, value: "
                    "1}\nexpect:\n  outcome: done\n  events: [" +
                        pattern + "]\n")
        .passed();
  };
  EXPECT_TRUE(run("{event: log, path: /greet, severity: info, message: ell}"));
  EXPECT_FALSE(run("{event: log, path: /greet, severity: warning}"));
  EXPECT_TRUE(run("{event: input, data: {type: number, attempt: 1}}"));
  EXPECT_FALSE(run("{event: input, data: {type: text}}"));
  EXPECT_TRUE(run("{event: exited, path: /wait, at: 1}"));
  EXPECT_FALSE(run("{event: exited, path: /wait, at: 1.1}"));
  EXPECT_TRUE(run("{event: feedback, command: input, accepted: true}"));
  EXPECT_FALSE(run("{event: feedback, command: input, accepted: false}"));
  EXPECT_TRUE(run("'finished done'"));
  EXPECT_FALSE(run("'finished aborted'"));
}

TEST(Runner, ARefusedOperatorStepFailsTheTestWithTheReason) {
  const Greeter dir;
  const TestResult r = run_file(dir, "refused.test.yaml", R"(format: 1
run: {behavior: greeter.yaml}
operator:
  - {at: 0.5, do: lock, path: /greet}
  - {on: input /ask, do: answer, value: 1}
expect: {outcome: done}
)");
  ASSERT_EQ(r.verdict, Verdict::failed);
  EXPECT_EQ(differences(r),
            (std::vector<std::string>{
                "operator step 1 (lock /greet): expected accepted, got refused: '/greet' is not active"}));
  const Difference& d = r.differences.front();
  EXPECT_EQ(d.where.line, 4u);
  // The events around the refusal, the refusal itself marked.
  EXPECT_NE(lines_of(d.context).find(">      0.500 s  feedback lock #1 refused: '/greet' is not active"),
            std::string::npos)
      << lines_of(d.context);
}

TEST(Runner, AnExpectedRefusalMustHappenWithItsReason) {
  const Greeter dir;
  const std::string head = "format: 1\nrun: {behavior: greeter.yaml}\noperator:\n";
  const std::string tail = "  - {on: input /ask, do: answer, value: 1}\nexpect: {outcome: done}\n";
  EXPECT_TRUE(run_file(dir, "a.test.yaml", head + "  - {do: unlock, refused: nothing is locked}\n" + tail).passed());
  EXPECT_EQ(differences(run_file(dir, "b.test.yaml", head + "  - {do: unlock, refused: not active}\n" + tail)),
            (std::vector<std::string>{"operator step 1 (unlock): expected refused saying 'not active', got refused "
                                      "saying 'nothing is locked'"}));
  EXPECT_EQ(
      differences(run_file(dir, "c.test.yaml", head + "  - {do: lock, refused: true}\n  - {do: unlock}\n" + tail)),
      (std::vector<std::string>{"operator step 1 (lock): expected refused, got accepted"}));
}

TEST(Runner, AStepWhoseTriggerNeverHappensIsReported) {
  const Greeter dir;
  const TestResult r = run_file(dir, "never.test.yaml", R"(format: 1
run: {behavior: greeter.yaml}
operator:
  - {on: input /ask, do: answer, value: 1}
  - {on: requested /goodbye, do: confirm}
expect: {outcome: done}
)");
  EXPECT_EQ(differences(r), (std::vector<std::string>{"operator step 2 (confirm): expected to run (on: requested "
                                                      "/goodbye), got it never ran: the run finished with 'done' at "
                                                      "1.000 s"}));
}

TEST(Runner, StepsRunInOrderAtTheirTimes) {
  const Greeter dir;
  const TestResult r = run_file(dir, "order.test.yaml", R"(format: 1
run: {behavior: greeter.yaml}
operator:
  - {at: 0.3, do: pause}
  - {after: 2, do: resume}
  - {at: 1, do: autonomy, level: low}
  - {on: input /ask, after: 0.5, do: answer, value: 2}
expect:
  outcome: done
  events:
    - {event: paused, at: 0.3}
    - {event: resumed, at: 2.3}
    - {event: autonomy, level: low, at: 2.3}
    - {event: exited, path: /wait, outcome: done, at: 3}
    - {event: exited, path: /ask, outcome: received, at: 3.5}
)");
  EXPECT_TRUE(r.passed()) << format_result(r);
}

TEST(Runner, AWaitingBehaviorIsRunningAndSaysWhatItWaitsFor) {
  const Greeter dir;
  const TestResult waiting =
      run_file(dir, "w.test.yaml", "format: 1\nrun: {behavior: greeter.yaml}\nexpect: {status: running}\n");
  EXPECT_TRUE(waiting.passed()) << format_result(waiting);
  EXPECT_EQ(waiting.ended, std::chrono::seconds(1));  // it stops where nothing more can happen
  const TestResult r =
      run_file(dir, "x.test.yaml", "format: 1\nrun: {behavior: greeter.yaml}\nexpect: {outcome: done}\n");
  EXPECT_EQ(differences(r), (std::vector<std::string>{
                                "status: expected finished with 'done', got waiting at 1.000 s with nothing scheduled "
                                "and no operator step left to move it on (active: /ask waits for input)"}));
}

TEST(Runner, ASubstituteThatReturnsNothingWaitsForTheOperator) {
  const Greeter dir;
  const TestResult r = run_file(dir, "idle.test.yaml", R"(format: 1
run: {behavior: greeter.yaml}
substitutes: [{path: /wait}]
expect: {outcome: done}
)");
  EXPECT_EQ(r.ended, Time{});
  EXPECT_EQ(differences(r), (std::vector<std::string>{
                                "status: expected finished with 'done', got waiting at 0.000 s with nothing scheduled "
                                "and no operator step left to move it on (active: /wait (a substitute that returns "
                                "nothing))"}));
  // The operator moves it on.
  const TestResult forced = run_file(dir, "forced.test.yaml", R"(format: 1
run: {behavior: greeter.yaml}
substitutes: [{path: /wait}]
operator:
  - {at: 2, do: force, outcome: done}
expect: {status: running, events: [{event: exited, path: /wait, outcome: done, at: 2}, input /ask]}
)");
  EXPECT_TRUE(forced.passed()) << format_result(forced);
  EXPECT_EQ(forced.ended, std::chrono::seconds(2));
}

TEST(Runner, TheTimeLimitStopsTheRun) {
  const Scratch dir;
  const TestResult r = run_file(dir, "limit.test.yaml", R"(format: 1
run: {state: Wait}
parameters: {seconds: 100}
time_limit: 30
expect: {outcome: done}
)");
  EXPECT_EQ(r.ended, std::chrono::seconds(30));
  EXPECT_EQ(differences(r), (std::vector<std::string>{"status: expected finished with 'done', got still running at "
                                                      "the time limit of 30.000 s (active: /Wait)"}));
  const TestResult running = run_file(dir, "running.test.yaml", R"(format: 1
run: {state: Wait}
parameters: {seconds: 100}
time_limit: 30
expect: {status: running}
)");
  EXPECT_TRUE(running.passed());
}

TEST(Runner, ABehaviorThatNeverLetsTimePassIsStopped) {
  const Scratch dir;
  dir.write("spin.yaml", R"(format: 1
name: Spin
interface: {outcomes: [done]}
root:
  container: state_machine
  initial: wait
  states:
    - {name: wait, implementation: Wait, parameters: {seconds: 5}, rate: 2e9, transitions: {done: done}}
)");
  const TestResult r =
      run_file(dir, "spin.test.yaml", "format: 1\nrun: {behavior: spin.yaml}\nexpect: {outcome: done}\n",
               {.max_ticks_per_instant = 50});
  ASSERT_EQ(r.verdict, Verdict::failed);
  EXPECT_EQ(differences(r), (std::vector<std::string>{"status: expected finished with 'done', got ticked more than 50 "
                                                      "times at 0.000 s without letting time pass (a tick rate above "
                                                      "1e9 per second?); active: /wait"}));
}

TEST(Runner, ExpectedFailuresAndPreemption) {
  const Scratch dir;
  const std::string calc =
      "format: 1\nrun: {state: Calculation}\nparameters: {expression: x * 2}\ninputs: {input_value: two}\n";
  EXPECT_TRUE(run_file(dir, "a.test.yaml", calc + "expect: {failure: /Calculation}\n").passed());
  const TestResult other = run_file(dir, "b.test.yaml", calc + "expect: {failure: division by zero}\n");
  ASSERT_EQ(other.differences.size(), 1u);
  EXPECT_EQ(other.differences[0].what, "failure");
  EXPECT_EQ(other.differences[0].expected, "a failure saying 'division by zero'");
  EXPECT_NE(other.differences[0].actual.find("/Calculation"), std::string::npos);
  const TestResult not_failed =
      run_file(dir, "c.test.yaml", "format: 1\nrun: {state: Wait}\nexpect: {status: failed}\n");
  EXPECT_EQ(differences(not_failed),
            (std::vector<std::string>{"status: expected failed, got finished with 'done' at 1.000 s"}));
  EXPECT_TRUE(
      run_file(dir, "d.test.yaml",
               "format: 1\nrun: {state: Wait}\noperator: [{at: 0.5, do: preempt}]\nexpect: {status: preempted}\n")
          .passed());
}

TEST(Runner, StateTestsTakeGuardsAndInputsAndCheckThem) {
  const Scratch dir;
  const TestResult r = run_file(dir, "guard.test.yaml", R"(format: 1
run:
  state: Decision
  autonomy: {far: high}
parameters: {outcomes: [near, far], expression: "x > 10 and 'far' or 'near'"}
inputs: {input_value: 25}
operator:
  - {on: requested /Decision far, after: 1, do: confirm, outcome: far}
expect:
  outcome: far
  events: ['requested /Decision far', {event: finished, at: 1}]
)");
  EXPECT_TRUE(r.passed()) << format_result(r);
  const TestResult bad = run_file(dir, "bad.test.yaml", R"(format: 1
run:
  state: Decision
  autonomy: {farther: high}
parameters: {outcomes: [near, far], expression: "'far'"}
inputs: {value: 25}
expect: {outcome: farthest, outputs: {result: 1}}
)");
  ASSERT_EQ(bad.verdict, Verdict::error);
  EXPECT_EQ(located(bad.diagnostics),
            (std::vector<std::string>{
                "4:14: bad-value: 'farther' is not an outcome of Decision (its outcomes: near, far)",
                "6:10: input-unknown: 'value' is not an input key of Decision (its input keys: input_value)",
            }));
}

TEST(Runner, WhatTheTestNamesMustExist) {
  const Scratch dir;
  const TestResult unknown = run_file(dir, "a.test.yaml", "format: 1\nrun: {state: Wiat}\nexpect: {outcome: done}\n");
  EXPECT_EQ(located(unknown.diagnostics),
            (std::vector<std::string>{
                "2:6: implementation-unknown: the state library has no implementation 'Wiat': did you mean 'Wait'?"}));
  const TestResult parameter = run_file(
      dir, "b.test.yaml", "format: 1\nrun: {state: Wait}\nparameters: {seconds: -1}\nexpect: {outcome: done}\n");
  ASSERT_EQ(parameter.diagnostics.size(), 1u);
  EXPECT_EQ(parameter.diagnostics[0].code, "parameter-mismatch");
  EXPECT_EQ(parameter.diagnostics[0].where.line, 3u);
  // Each parameter where it is written, with the checker's codes.
  const TestResult parameters = run_file(dir, "e.test.yaml",
                                         "format: 1\nrun: {state: Decision}\nparameters:\n  outcome: [a]\n  "
                                         "expression: \"'a'\"\nexpect: {status: finished}\n");
  EXPECT_EQ(located(parameters.diagnostics),
            (std::vector<std::string>{
                "4:3: parameter-unknown: state 'Decision' has no parameter 'outcome': did you mean 'outcomes'?",
                "2:6: parameter-missing: state 'Decision': parameter 'outcomes' has no value and no default: give it "
                "one under 'parameters:'",
            }));
  const TestResult expectations =
      run_file(dir, "c.test.yaml", "format: 1\nrun: {state: Wait}\nexpect: {outcome: finished, outputs: {data: 1}}\n");
  EXPECT_EQ(located(expectations.diagnostics),
            (std::vector<std::string>{"3:19: bad-value: 'finished' is not an outcome of Wait (its outcomes: done)",
                                      "3:39: bad-value: 'data' is not an output key of Wait (its output keys: none)"}));
}

TEST(Runner, ABehaviorThatDoesNotCheckIsReportedInItsOwnFile) {
  const Scratch dir;
  const auto doc = dir.write("broken.yaml", R"(format: 1
name: Broken
interface: {outcomes: [done]}
root:
  container: state_machine
  initial: wait
  states:
    - {name: wait, implementation: Wait, transitions: {done: nowhere}}
)");
  const TestResult r =
      run_file(dir, "broken.test.yaml", "format: 1\nrun: {behavior: broken.yaml}\nexpect: {outcome: done}\n");
  ASSERT_EQ(r.verdict, Verdict::error);
  ASSERT_FALSE(r.diagnostics.empty());
  EXPECT_EQ(r.diagnostics[0].file, doc.string());
  EXPECT_EQ(r.diagnostics[0].where.line, 8u);
  const TestResult missing =
      run_file(dir, "missing.test.yaml", "format: 1\nrun: {behavior: gone.yaml}\nexpect: {outcome: done}\n");
  ASSERT_EQ(missing.diagnostics.size(), 1u);
  EXPECT_EQ(missing.diagnostics[0].code, "file-unreadable");
  EXPECT_EQ(missing.diagnostics[0].where.line, 2u);  // where the test names it
  const TestResult input = run_file(dir, "input.test.yaml", R"(format: 1
run: {behavior: ../nothing.yaml}
expect: {outcome: done}
)");
  EXPECT_EQ(input.verdict, Verdict::error);
}

TEST(Substitutes, ByPathAndByImplementationWithTheirOutputs) {
  const Greeter dir;
  const TestResult r = run_file(dir, "subst.test.yaml", R"(format: 1
run: {behavior: greeter.yaml}
substitutes:
  - {path: /wait, outcome: done, after: 3}
  - {implementation: Input, outcome: received, after: 0.5, outputs: {data: 12}}
expect:
  outcome: done
  outputs: {count: 12}
  events:
    - log /wait substitute for Wait, entered the 1st time
    - {event: exited, path: /wait, outcome: done, at: 3}
    - {event: exited, path: /ask, outcome: received, at: 3.5}
)");
  EXPECT_TRUE(r.passed()) << format_result(r);
}

TEST(Substitutes, TakeTheNextEntryEachTimeTheyAreEnteredAndKeepTheLast) {
  const Greeter dir;
  const TestResult r = run_file(dir, "entries.test.yaml", R"(format: 1
run: {behavior: greeter.yaml}
substitutes:
  - path: /wait
    returns: [{outcome: done, after: 1}, {outcome: done, after: 2}]
operator:
  - {at: 0.5, do: repeat, path: /wait}
  - {at: 1.5, do: repeat, path: /wait}
expect:
  status: running
  events:
    - {event: log, path: /wait, message: "entered the 1st time: returns 'done' after 1 s", at: 0}
    - {event: log, path: /wait, message: "entered the 2nd time: returns 'done' after 2 s", at: 0.5}
    - {event: log, path: /wait, message: "entered the 3rd time: returns 'done' after 2 s", at: 1.5}
    - {event: exited, path: /wait, outcome: done, at: 3.5}
    - input /ask
)");
  EXPECT_TRUE(r.passed()) << format_result(r);
}

TEST(Substitutes, ThatFitNothingOrDoNotFitAreErrors) {
  const Greeter dir;
  const TestResult r = run_file(dir, "misfit.test.yaml", R"(format: 1
run: {behavior: greeter.yaml}
substitutes:
  - {path: /wiat, outcome: done}
  - {implementation: Navigate, outcome: done}
  - {path: /ask, outcome: answered, outputs: {value: 1}}
expect: {outcome: done}
)");
  ASSERT_EQ(r.verdict, Verdict::error);
  EXPECT_EQ(located(r.diagnostics),
            (std::vector<std::string>{
                "6:5: substitute-mismatch: the substitute for /ask returns 'answered', which /ask does not have (its "
                "outcomes: received, aborted)",
                "6:47: substitute-mismatch: the substitute for /ask writes 'value', which is not an output key of "
                "/ask (its output keys: data)",
                "4:5: substitute-unused: there is no state at /wiat to substitute: did you mean /wait?",
                "5:5: substitute-unused: no state uses implementation 'Navigate', so nothing is substituted",
            }));
}

TEST(Substitutes, TimePausedDoesNotCount) {
  const Scratch dir;
  const TestResult r = run_file(dir, "paused.test.yaml", R"(format: 1
run: {state: Wait}
substitutes: [{implementation: Wait, outcome: done, after: 2}]
operator:
  - {at: 1, do: pause}
  - {at: 4, do: resume}
expect:
  outcome: done
  events: [{event: finished, at: 5}]
)");
  EXPECT_TRUE(r.passed()) << format_result(r);
}

TEST(Switch, ToANewVersionWhileLockedThenUnlock) {
  const Greeter dir;
  dir.write("greeter_v2.yaml", document(1.0, "See you."));
  const TestResult r = run_file(dir, "switch.test.yaml", R"(format: 1
run: {behavior: greeter.yaml}
operator:
  - {at: 0.5, do: switch, file: greeter_v2.yaml, refused: no state is locked}
  - {do: lock, path: /wait}
  - {after: 0.1, do: switch, file: greeter_v2.yaml}
  - {after: 0.1, do: unlock}
  - {on: input /ask, do: answer, value: 3}
expect:
  outcome: done
  outputs: {count: 3}
  events:
    - {event: exited, path: /wait, at: 1}
    - log /goodbye See you.
)");
  EXPECT_TRUE(r.passed()) << format_result(r);
  bool switched = false;
  for (const auto& e : r.events) switched = switched || e.line.rfind("switched to 'Greeter'", 0) == 0;
  EXPECT_TRUE(switched);
}

TEST(Switch, ADocumentThatDoesNotReadIsAnErrorBeforeAnythingRuns) {
  const Greeter dir;
  dir.write("bad_v2.yaml", "format: 1\nname: [\n");
  const TestResult r = run_file(dir, "switch.test.yaml", R"(format: 1
run: {behavior: greeter.yaml}
operator:
  - {do: lock}
  - {do: switch, file: bad_v2.yaml}
expect: {status: running}
)");
  ASSERT_EQ(r.verdict, Verdict::error);
  ASSERT_FALSE(r.diagnostics.empty());
  EXPECT_EQ(r.diagnostics[0].code, "yaml-syntax");
  EXPECT_EQ(r.diagnostics[0].file, (dir.path() / "bad_v2.yaml").string());
  EXPECT_TRUE(r.events.empty());
}

/// Writes the environment variable its parameter names to its output key, as a state that reads its
/// configuration from the environment does when it starts.
class ReadEnvironment final : public State {
public:
  explicit ReadEnvironment(const Parameters& p) : name_(p.get<std::string>("name")) {}
  static StateSpec spec() {
    return {.description = "writes an environment variable to 'value'",
            .outcomes = {"done"},
            .output_keys = {{"value", "the variable's value, or null"}},
            .parameters = {{.name = "name", .type = ParamType::text, .doc = "the variable"}}};
  }
  Outcome execute(Context& ctx) override {
    const char* v = std::getenv(name_.c_str());
    ctx.set("value", v ? Value(v) : Value());
    return ctx.outcome("done");
  }

private:
  std::string name_;
};

TEST(Environment, IsSetWhileTheTestRunsAndPutBackAfter) {
  StateRegistry registry;
  registry.add<ReadEnvironment>("ReadEnvironment");
  const Scratch dir;
  const auto test = [&](const std::string& value) {
    const TestParse p = load_test(dir.write("env.test.yaml", R"(format: 1
run: {state: ReadEnvironment}
parameters: {name: TANDEM_TEST_VARIABLE}
environment:
  TANDEM_TEST_VARIABLE: )" + value + R"(
expect:
  outcome: done
  outputs: {value: )" + (value.front() == '{' ? (dir.path() / "site.yaml").string() : value) +
                                                                 R"(}
)"));
    EXPECT_TRUE(p.ok()) << (p.diagnostics.empty() ? "" : model::format(p.diagnostics[0]));
    return run_test(p.test, registry);
  };
  ::unsetenv("TANDEM_TEST_VARIABLE");
  const TestResult set = test("from-the-test");
  EXPECT_TRUE(set.passed()) << format_result(set);
  EXPECT_EQ(std::getenv("TANDEM_TEST_VARIABLE"), nullptr);

  ::setenv("TANDEM_TEST_VARIABLE", "from-outside", 1);
  const TestResult file = test("{file: site.yaml}");
  EXPECT_TRUE(file.passed()) << format_result(file);
  ASSERT_NE(std::getenv("TANDEM_TEST_VARIABLE"), nullptr);
  EXPECT_STREQ(std::getenv("TANDEM_TEST_VARIABLE"), "from-outside");
  ::unsetenv("TANDEM_TEST_VARIABLE");
}

TEST(Reports, JUnitXmlCountsAndEscapes) {
  TestResult passed;
  passed.name = "ok";
  passed.file = "t/ok.test.yaml";
  passed.verdict = Verdict::passed;
  TestResult failed;
  failed.name = "a <b> & \"c\"";
  failed.file = "t/f.test.yaml";
  failed.verdict = Verdict::failed;
  failed.differences.push_back({"outcome", "'x'", "'y & z'", {3, 5}, {"  line <1>"}});
  TestResult invalid = invalid_test(parse_test("format: 1\n", "t/bad.test.yaml"));
  const std::string xml = junit_xml({passed, failed, invalid});
  EXPECT_EQ(
      xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites tests=\"3\" failures=\"1\" errors=\"1\"", 0),
      0u)
      << xml;
  EXPECT_NE(xml.find("<testcase name=\"a &lt;b&gt; &amp; &quot;c&quot;\" classname=\"t\" file=\"t/f.test.yaml\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<failure message=\"t/f.test.yaml:3:5: outcome: expected 'x', got 'y &amp; z'\" type=\"failed\">"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("  line &lt;1&gt;"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<error message=\"t/bad.test.yaml:1:1: error: the test does not say what it runs"),
            std::string::npos)
      << xml;
  EXPECT_EQ(xml.find("<failure", xml.find("name=\"ok\"")), xml.find("<failure"));  // the passed test has none
}

TEST(Reports, APassingTestIsOneLine) {
  TestResult r;
  r.name = "ok";
  r.file = "ok.test.yaml";
  r.verdict = Verdict::passed;
  r.ended = std::chrono::milliseconds(2500);
  EXPECT_EQ(format_result(r), "PASS  ok  (ok.test.yaml, 2.500 s simulated)\n");
  const TestResult invalid = invalid_test(parse_test("", "empty.test.yaml"));
  EXPECT_EQ(format_result(invalid),
            "ERROR empty  (empty.test.yaml)\n"
            "  empty.test.yaml:1:1: error: the file is empty: a test file starts with 'format: 1' [missing-field]\n");
}

}  // namespace
}  // namespace tandem::testing
