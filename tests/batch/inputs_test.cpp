#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "robosolve/batch/inputs.hpp"
#include "robosolve/problems/kind.hpp"

namespace fs = std::filesystem;
using namespace robosolve;

namespace {

std::string freshDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("robosolve_batch_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

void write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

}  // namespace

TEST_CASE("a directory stands for its *.json files, recursively, sorted by path", "[batch]") {
  const std::string d = freshDir("expand");
  for (const char* f : {"b.json", "a/z.json", "a/b/c.json", "a.json", "notes.txt", "c.json.bak"}) write(d + "/" + f, "{}");
  const auto paths = batch::expandPaths({d, "-", "x.json"}, true);
  CHECK(paths == std::vector<std::string>{d + "/a.json", d + "/a/b/c.json", d + "/a/z.json", d + "/b.json", "-", "x.json"});
  CHECK(batch::expandPaths({d}, false) == std::vector<std::string>{d});  // kind subcommands: no expansion
}

TEST_CASE("each case of a batch has a source and a name for its output files", "[batch]") {
  const std::string d = freshDir("load");
  write(d + "/arr.json", R"([{"problem": "inertia"}, {"problem": "tasks"}])");
  write(d + "/one.json", R"({"problem": "inertia"})");
  std::FILE* in = std::tmpfile();
  std::fputs(R"({"problem": "pdgain"})", in);
  std::rewind(in);
  const batch::Batch b = batch::loadBatch({d + "/arr.json", "-", d + "/one.json", d + "/missing.json", "-"}, in);
  std::fclose(in);
  REQUIRE(b.items.size() == 6);
  CHECK(b.items[0].source == d + "/arr.json[0]");
  CHECK(b.items[0].name == "arr-0");
  CHECK(b.items[1].name == "arr-1");
  CHECK(b.items[2].source == "<stdin>");
  CHECK(b.items[2].name == "stdin");
  CHECK(b.items[2].root->json()["problem"] == "pdgain");
  CHECK(b.items[3].name == "one");
  CHECK_FALSE(b.items[4].root);  // a missing file is one failed item in its place
  CHECK(b.items[4].failure->line() == "no such file");
  CHECK(b.items[5].failure->line().find("not valid JSON") == 0);  // standard input is read once
  CHECK_FALSE(b.singleObject);
}

TEST_CASE("one path holding one case object is the --json single-object shape", "[batch]") {
  const std::string d = freshDir("single");
  write(d + "/one.json", R"({"problem": "inertia"})");
  write(d + "/arr.json", R"([{"problem": "inertia"}])");
  CHECK(batch::loadBatch({d + "/one.json"}).singleObject);
  CHECK_FALSE(batch::loadBatch({d + "/arr.json"}).singleObject);
  CHECK_FALSE(batch::loadBatch({d + "/one.json", d + "/one.json"}).singleObject);
}

TEST_CASE("a file option names one file, a {} pattern or a directory one file per case", "[batch]") {
  const std::string d = freshDir("names");
  CHECK(problems::outputPath("arm.svg", "ex1", ".svg") == "arm.svg");
  CHECK(problems::outputPath("out/", "ex1", ".svg") == "out/ex1.svg");
  CHECK(problems::outputPath(d, "arr-2", ".csv") == d + "/arr-2.csv");  // an existing directory
  CHECK(problems::outputPath("plots/{}-arm.svg", "arr-2", ".svg") == "plots/arr-2-arm.svg");
  CHECK(problems::outputPath("{}/{}.svg", "a", ".svg") == "a/a.svg");
  CHECK(problems::outputPath("out/", "", ".svg") == "out/case.svg");
  CHECK_FALSE(problems::namesFilePerCase("arm.svg"));
  CHECK(problems::namesFilePerCase("out/"));
  CHECK(problems::namesFilePerCase("{}.svg"));
}
