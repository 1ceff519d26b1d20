#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>
#include <string_view>

namespace {

// How many test cases passed the command line's filters, seen by a listener at the end of
// the run. ctest runs every test as `--test-case=<name>`: a name that no longer matches (a
// ';' in a TEST_CASE name splits it into two CMake list items, for instance) would otherwise
// run nothing and pass.
unsigned matched_test_cases = 0;

struct FilterMatchCounter : doctest::IReporter {
  explicit FilterMatchCounter(const doctest::ContextOptions&) {}
  void report_query(const doctest::QueryData&) override {}
  void test_run_start() override {}
  void test_run_end(const doctest::TestRunStats& stats) override { matched_test_cases = stats.numTestCasesPassingFilters; }
  void test_case_start(const doctest::TestCaseData&) override {}
  void test_case_reenter(const doctest::TestCaseData&) override {}
  void test_case_end(const doctest::CurrentTestCaseStats&) override {}
  void test_case_exception(const doctest::TestCaseException&) override {}
  void subcase_start(const doctest::SubcaseSignature&) override {}
  void subcase_end() override {}
  void log_assert(const doctest::AssertData&) override {}
  void log_message(const doctest::MessageData&) override {}
  void test_case_skipped(const doctest::TestCaseData&) override {}
};

}  // namespace

REGISTER_LISTENER("grl_filter_match_counter", 1, FilterMatchCounter);

int main(int argc, char** argv) {
  doctest::Context context;
#ifdef GRL_REQUIRE_ALL_TESTS
  // A test case marked doctest::skip() is neither listed (so ctest never registers it) nor
  // run; under GRL_REQUIRE_ALL_TESTS (the presets) it is listed and run like any other.
  context.setOption("no-skip", true);
#endif
  context.applyCommandLine(argc, argv);
  const int status = context.run();
  if (context.shouldExit()) return status;  // --help, --list-test-cases, ...
  bool filtered = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    filtered = filtered || a.substr(0, 12) == "--test-case=" || a.substr(0, 4) == "-tc=";
  }
  if (filtered && matched_test_cases == 0) {
    std::fprintf(stderr, "doctest: no test case matches the --test-case filter; nothing ran\n");
    return status != 0 ? status : 1;
  }
  return status;
}
