#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>

#include "robosolve/batch/printer.hpp"

using namespace robosolve;

namespace {

// stdout and stderr of a Printer, in memory.
struct Streams {
  char *outBuf = nullptr, *errBuf = nullptr;
  size_t outSize = 0, errSize = 0;
  std::FILE* out = open_memstream(&outBuf, &outSize);
  std::FILE* err = open_memstream(&errBuf, &errSize);
  std::string o() { std::fflush(out); return std::string(outBuf, outSize); }
  std::string e() { std::fflush(err); return std::string(errBuf, errSize); }
  ~Streams() {
    std::fclose(out);
    std::fclose(err);
    std::free(outBuf);
    std::free(errBuf);
  }
};

batch::Outcome line(int k) { return {ExitCode::Solved, "{\"k\":" + std::to_string(k) + "}\n", ""}; }

}  // namespace

TEST_CASE("outcomes arriving out of order are printed in input order, each as soon as it can be", "[batch]") {
  Streams s;
  batch::PrinterSetup setup;
  setup.cases = 4;
  setup.format = batch::Format::Jsonl;
  setup.out = s.out;
  setup.err = s.err;
  batch::Printer p(setup);
  p.deliver(1, line(1));
  CHECK(s.o().empty());  // case 0 is not there yet
  p.deliver(0, line(0));
  CHECK(s.o() == "{\"k\":0}\n{\"k\":1}\n");
  p.deliver(3, {ExitCode::BadInput, "{\"k\":3}\n", "f.json: robot: missing field\n"});
  CHECK(s.e().empty());  // errors come in order too
  p.deliver(2, line(2));
  CHECK(s.o() == "{\"k\":0}\n{\"k\":1}\n{\"k\":2}\n{\"k\":3}\n");
  CHECK(s.e() == "f.json: robot: missing field\n");
  CHECK(p.finish() == 1);
}

TEST_CASE("the summary counts solved and failed cases; no progress bar unless asked", "[batch]") {
  Streams s;
  batch::PrinterSetup setup;
  setup.cases = 2;
  setup.format = batch::Format::Jsonl;
  setup.summary = true;
  setup.out = s.out;
  setup.err = s.err;
  batch::Printer p(setup);
  p.deliver(0, line(0));
  p.deliver(1, {ExitCode::Unsolvable, "{}\n", "x.json: no answer\n"});
  CHECK(p.finish() == 1);
  const std::string e = s.e();
  CHECK_THAT(e, Catch::Matches("x\\.json: no answer\n1 solved, 1 failed, [0-9]+\\.[0-9] s\n"));
}

TEST_CASE("option --json gathers the objects into one array, or one object for a single case", "[batch]") {
  for (bool single : {false, true}) {
    Streams s;
    batch::PrinterSetup setup;
    setup.cases = 1;
    setup.format = batch::Format::Json;
    setup.singleObject = single;
    setup.out = s.out;
    setup.err = s.err;
    batch::Printer p(setup);
    p.deliver(0, {ExitCode::Solved, "{\"a\":1}", ""});
    CHECK(p.finish() == 0);
    auto j = nlohmann::json::parse(s.o());
    CHECK(j.is_array() == !single);
  }
}
