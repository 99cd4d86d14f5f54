// The behavior library over HTTP, with no robot: list, read, write with the version read (and
// the conflict when the file changed on disk since), remove, check, format, the state library;
// and the static files of the UI, never anything outside their directory.

#include <gtest/gtest.h>

#include "ocs/support/station.hpp"
#include "tandem/ocs/http.hpp"
#include "tandem/ocs/library.hpp"

namespace tandem::ocs::testing {
namespace {

/// A station with no robot: the library can be edited all the same.
struct Editor {
  TempDir dir;
  std::unique_ptr<StationUnderTest> station;

  Editor() {
    write_text(dir / "library/patrol.yaml", kPatrol);
    write_text(dir / "ui/index.html", "<!doctype html><title>Tandem</title>");
    write_text(dir / "ui/assets/app.js", "console.log('tandem')");
    write_text(dir / "ui/assets/style.css", "body{}");
    write_text(dir / "secret.txt", "not for the browser");
    StationOptions options = station_options(std::nullopt, dir / "library");
    options.server.ui = dir / "ui";
    station = std::make_unique<StationUnderTest>(std::move(options));
  }
  [[nodiscard]] std::uint16_t port() const { return station->port(); }
};

TEST(Library, ListsAndReadsTheDocuments) {
  Editor e;
  auto r = http(e.port(), "GET", "/api/library", kObserverToken);
  ASSERT_EQ(r.status, 200) << r.body;
  ASSERT_EQ(r.json()["files"].size(), 1u);
  const Value entry = r.json()["files"][0];
  EXPECT_EQ(entry["file"], "patrol.yaml");
  EXPECT_EQ(entry["name"], "Patrol");
  EXPECT_EQ(entry["ok"], true);
  EXPECT_EQ(entry["version"], version_of(kPatrol));
  EXPECT_EQ(entry["hash"], model::document_hash(model::parse_document(kPatrol).document));

  r = http(e.port(), "GET", "/api/library/patrol.yaml", kObserverToken);
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.json()["text"], kPatrol);
  EXPECT_EQ(r.json()["version"], version_of(kPatrol));
  EXPECT_EQ(r.json()["document"]["name"], "Patrol");
  EXPECT_EQ(r.header("etag"), "\"" + version_of(kPatrol) + "\"");
  r = http(e.port(), "GET", "/api/library/patrol.yaml?raw", kObserverToken);
  EXPECT_EQ(r.body, kPatrol);
  EXPECT_EQ(r.header("content-type"), "application/yaml");
  EXPECT_EQ(http(e.port(), "GET", "/api/library/none.yaml", kObserverToken).status, 404);
  EXPECT_EQ(http(e.port(), "GET", "/api/library/..%2Fsecret.txt", kObserverToken).status, 400);
  EXPECT_EQ(http(e.port(), "GET", "/api/library/.hidden.yaml", kObserverToken).status, 400);
}

TEST(Library, WritesWithTheVersionReadAndKeepsBothOnAConflict) {
  Editor e;
  const std::string base = version_of(kPatrol);
  std::string mine = kPatrol;
  mine.replace(mine.find("Goes from"), 4, "Walks");
  // Someone changes the file on disk after it was read ...
  std::string theirs = kPatrol;
  theirs.replace(theirs.find("Goes from"), 4, "Runs");
  write_text(e.dir / "library/patrol.yaml", theirs);
  // ... so the write made against the version read is refused, with both versions kept.
  auto r = http_json(e.port(), "PUT", "/api/library/patrol.yaml", kSupervisorToken, {{"text", mine}, {"base", base}});
  ASSERT_EQ(r.status, 409) << r.body;
  EXPECT_EQ(r.json()["current"]["text"], theirs);
  EXPECT_EQ(r.json()["current"]["version"], version_of(theirs));
  const std::string saved = r.json()["sent"]["saved_as"];
  EXPECT_EQ(read_text(e.dir / "library" / saved), mine);
  EXPECT_EQ(read_text(e.dir / "library/patrol.yaml"), theirs);
  // The copy is no part of the library.
  EXPECT_EQ(http(e.port(), "GET", "/api/library", kObserverToken).json()["files"].size(), 1u);

  // Against the current version it is written, atomically, and the new version is returned.
  r = http_json(e.port(), "PUT", "/api/library/patrol.yaml", kSupervisorToken,
                {{"text", mine}, {"base", version_of(theirs)}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["version"], version_of(mine));
  EXPECT_EQ(read_text(e.dir / "library/patrol.yaml"), mine);

  // Raw YAML with If-Match works the same way.
  r = http(e.port(), "PUT", "/api/library/patrol.yaml", kSupervisorToken, kPatrol,
           {{"If-Match", "\"" + version_of(theirs) + "\""}, {"Content-Type", "application/yaml"}});
  EXPECT_EQ(r.status, 409);
  r = http(e.port(), "PUT", "/api/library/patrol.yaml", kSupervisorToken, kPatrol,
           {{"If-Match", "\"" + version_of(mine) + "\""}, {"Content-Type", "application/yaml"}});
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(read_text(e.dir / "library/patrol.yaml"), kPatrol);
}

TEST(Library, CreatesRemovesAndRefusesWhatIsNoDocument) {
  Editor e;
  std::string other = kPatrol;
  other.replace(other.find("name: Patrol"), 12, "name: Other");
  // A create must not overwrite: no base and the file exists is a conflict.
  auto r = http_json(e.port(), "PUT", "/api/library/patrol.yaml", kSupervisorToken, {{"text", other}});
  EXPECT_EQ(r.status, 409);
  r = http_json(e.port(), "PUT", "/api/library/other.yaml", kSupervisorToken, {{"text", other}});
  ASSERT_EQ(r.status, 201) << r.body;
  // A document given as JSON is written in the canonical YAML.
  const Value doc = model::to_json(model::parse_document(other).document);
  Value renamed = doc;
  renamed["name"] = "Third";
  r = http_json(e.port(), "PUT", "/api/library/third.yml", kSupervisorToken, {{"document", renamed}});
  ASSERT_EQ(r.status, 201) << r.body;
  EXPECT_EQ(read_text(e.dir / "library/third.yml"), model::write_document(model::document_from_json(renamed).document));
  // Two files may not hold the same behavior: embedded behaviors are found by name.
  r = http_json(e.port(), "PUT", "/api/library/copy.yaml", kSupervisorToken, {{"text", other}});
  EXPECT_EQ(r.status, 422);
  EXPECT_NE(r.body.find("other.yaml"), std::string::npos);
  // Not a document at all: nothing is written, the diagnostics say why.
  r = http_json(e.port(), "PUT", "/api/library/broken.yaml", kSupervisorToken, {{"text", "format: 1\nname: [x"}});
  EXPECT_EQ(r.status, 422);
  EXPECT_FALSE(r.json()["diagnostics"].empty());
  EXPECT_FALSE(std::filesystem::exists(e.dir / "library/broken.yaml"));
  EXPECT_EQ(http_json(e.port(), "PUT", "/api/library/..%2F..%2Fx.yaml", kSupervisorToken, {{"text", other}}).status,
            400);
  EXPECT_EQ(http_json(e.port(), "PUT", "/api/library/notes.txt", kSupervisorToken, {{"text", other}}).status, 400);

  // Remove needs the version too.
  EXPECT_EQ(http(e.port(), "DELETE", "/api/library/other.yaml", kSupervisorToken).status, 428);
  EXPECT_EQ(http(e.port(), "DELETE", "/api/library/other.yaml?base=0000000000000000", kSupervisorToken).status, 409);
  r = http(e.port(), "DELETE", "/api/library/other.yaml", kSupervisorToken, {},
           {{"If-Match", "\"" + version_of(other) + "\""}});
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_FALSE(std::filesystem::exists(e.dir / "library/other.yaml"));
  EXPECT_EQ(http(e.port(), "DELETE", "/api/library/other.yaml?base=x", kSupervisorToken).status, 404);
}

TEST(Library, ChecksWithTheModelsChecker) {
  Editor e;
  auto r = http_json(e.port(), "POST", "/api/check", kObserverToken, {{"file", "patrol.yaml"}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["ok"], true) << r.body;
  EXPECT_EQ(r.json()["errors"], 0);
  // A transition to nowhere and an unknown state implementation.
  std::string bad = kPatrol;
  bad.replace(bad.find("{next: inner, abort: failed}"), 28, "{next: nowhere, abort: failed}");
  bad.replace(bad.find("implementation: OperatorDecision"), 32, "implementation: Teleport");
  r = http_json(e.port(), "POST", "/api/check", kObserverToken, {{"text", bad}});
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.json()["ok"], false);
  std::set<std::string> codes;
  const Value checked = r.json();
  for (const auto& d : checked["diagnostics"]) codes.insert(d["code"].get<std::string>());
  EXPECT_TRUE(codes.count("implementation-unknown")) << r.body;
  EXPECT_GE(r.json()["errors"].get<int>(), 2) << r.body;
  for (const auto& d : checked["diagnostics"]) {
    EXPECT_TRUE(d.contains("path") && d.contains("message") && d.contains("severity")) << d.dump();
  }
  // Raw YAML, and a document that does not parse: its parse diagnostics.
  r = http(e.port(), "POST", "/api/check", kObserverToken, "format: 1\nname: [", {{"Content-Type", "text/yaml"}});
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.json()["ok"], false);
  EXPECT_EQ(http_json(e.port(), "POST", "/api/check", kObserverToken, {{"file", "none.yaml"}}).status, 400);
}

TEST(Library, FormatsToTheCanonicalText) {
  Editor e;
  const std::string messy = "name: Patrol\nformat: 1\n" + kPatrol.substr(kPatrol.find("description:"));
  auto r = http_json(e.port(), "POST", "/api/format", kObserverToken, {{"text", messy}});
  ASSERT_EQ(r.status, 200) << r.body;
  const std::string text = r.json()["text"];
  EXPECT_EQ(text, model::write_document(model::parse_document(kPatrol).document));
  EXPECT_EQ(r.json()["changed"], true);
  EXPECT_EQ(http_json(e.port(), "POST", "/api/format", kObserverToken, {{"text", "::"}}).status, 422);
}

TEST(Library, ServesTheStateLibraryWithNoRobot) {
  Editor e;
  const auto r = http(e.port(), "GET", "/api/states", kObserverToken);
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.json()["source"], "station");
  std::set<std::string> names;
  const Value states = r.json();
  for (const auto& s : states["states"]) names.insert(s["name"].get<std::string>());
  EXPECT_TRUE(names.count("OperatorDecision"));
  EXPECT_TRUE(names.count("Wait"));
  const Value status = http(e.port(), "GET", "/api/status", kObserverToken).json();
  EXPECT_EQ(status["robot"]["configured"], false);
  // Commands have nowhere to go.
  EXPECT_EQ(http_json(e.port(), "POST", "/api/start", kSupervisorToken, {{"file", "patrol.yaml"}}).status, 503);
  Client op(e.port(), kOperatorToken);
  const auto f = op.command(link::SetAutonomy{0, {Autonomy::low}});
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->accepted);
  EXPECT_NE(f->reason.find("no robot"), std::string::npos);
}

TEST(Library, UnknownRoutesAndMethodsSaySo) {
  Editor e;
  EXPECT_EQ(http(e.port(), "GET", "/api/nothing", kObserverToken).status, 404);
  EXPECT_EQ(http(e.port(), "POST", "/api/status", kObserverToken).status, 405);
  EXPECT_EQ(http(e.port(), "GET", "/api/check", kObserverToken).status, 405);
  EXPECT_EQ(http_json(e.port(), "POST", "/api/command", kObserverToken, {{"no", "type"}}).status, 400);
}

TEST(StaticFiles, ServesTheUiWithItsContentTypes) {
  Editor e;
  auto r = http(e.port(), "GET", "/");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.header("content-type"), "text/html; charset=utf-8");
  EXPECT_NE(r.body.find("Tandem"), std::string::npos);
  r = http(e.port(), "GET", "/assets/app.js");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.header("content-type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(http(e.port(), "GET", "/assets/style.css").header("content-type"), "text/css; charset=utf-8");
  EXPECT_EQ(http(e.port(), "GET", "/assets/missing.js").status, 404);
  // A route of the UI's own gets its index.html.
  EXPECT_EQ(http(e.port(), "GET", "/editor/patrol").body, read_text(e.dir / "ui/index.html"));
  EXPECT_EQ(http(e.port(), "POST", "/").status, 405);
  EXPECT_EQ(http(e.port(), "HEAD", "/assets/app.js").status, 200);
}

TEST(StaticFiles, NothingOutsideTheUiDirectory) {
  Editor e;
  for (const char* target : {"/../secret.txt", "/%2e%2e/secret.txt", "/assets/../../secret.txt", "/..%2fsecret.txt",
                             "/assets/%2e%2e/%2e%2e/secret.txt", "/%2e%2e%5csecret.txt", "/.hidden"}) {
    const auto r = http(e.port(), "GET", target);
    EXPECT_EQ(r.body.find("not for the browser"), std::string::npos) << target;
    EXPECT_NE(r.status, 0) << target << ": " << r.error;
  }
  // The rule itself, on paths as the server decodes them.
  const auto ui = e.dir / "ui";
  EXPECT_TRUE(static_file(ui, "/"));
  EXPECT_TRUE(static_file(ui, "/assets/app.js"));
  EXPECT_FALSE(static_file(ui, "/../secret.txt"));
  EXPECT_FALSE(static_file(ui, "/assets/../index.html"));
  EXPECT_FALSE(static_file(ui, "/a\\..\\b"));
  EXPECT_FALSE(static_file(ui, "relative"));
  std::filesystem::create_symlink(e.dir / "secret.txt", ui / "link.txt");
  EXPECT_FALSE(static_file(ui, "/link.txt"));  // a symbolic link that leads outside
  EXPECT_EQ(percent_decode("a%2Fb"), "a/b");
  EXPECT_FALSE(percent_decode("a%2"));
  EXPECT_FALSE(percent_decode("a%00b"));
  EXPECT_EQ(percent_decode("a+b", true), "a b");
  EXPECT_EQ(content_type_of("x.svg"), "image/svg+xml");
  EXPECT_EQ(content_type_of("x.unknown"), "application/octet-stream");
}

}  // namespace
}  // namespace tandem::ocs::testing
