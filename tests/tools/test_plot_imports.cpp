// The plot scripts of tools/ on a Python without matplotlib or numpy (a PYTHONPATH whose fake package
// raises ImportError): each names the module it cannot import and the Debian package that has it, and
// exits 2 before it reads its inputs, without a Python traceback. Needs only /usr/bin/python3.
#include <gtest/gtest.h>

#include <string>

#include "support/cli.h"
#include "support/paths.h"
#include "support/plot_check.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

class PlotImports : public test::TempDirTest {
 protected:
  // Runs `command` with PYTHONPATH set to a folder in which `module` is hidden.
  test::CliResult run_without(const std::string& module, const std::string& command) {
    return test::run_shell("PYTHONPATH=" + test::hide_python_module(path("hidden"), module) + " " + command);
  }
};

TEST_F(PlotImports, PlotStatisticsWithoutMatplotlibNamesItsDebianPackage) {
  // No such folder either: the packages are checked first, so that is not what the script says.
  const test::CliResult r = run_without("matplotlib", test::plot_statistics_script() + " " + path("nowhere"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output.find("not a folder"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("plot_statistics: error: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cannot import matplotlib (No module named 'matplotlib')"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Debian's python3-matplotlib"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("install with: sudo apt-get install python3-matplotlib"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << r.output;
}

TEST_F(PlotImports, PlotStatisticsWithoutNumpyNamesItsDebianPackage) {
  const test::CliResult r = run_without("numpy", test::plot_statistics_script() + " " + path("nowhere"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("cannot import numpy"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("python3-numpy"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("not a folder"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << r.output;
}

TEST_F(PlotImports, PlotAccuracyWithoutMatplotlibNamesItsDebianPackage) {
  const test::CliResult r = run_without("matplotlib", "/usr/bin/python3 " + test::source_dir() +
                                                          "/tools/plot_accuracy.py " + path("accuracy.csv") + " " +
                                                          path("accuracy.png"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("plot_accuracy: error: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("python3-matplotlib"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace sg
