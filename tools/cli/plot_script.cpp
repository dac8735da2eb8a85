#include "plot_script.hpp"

#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace adaptsph::cli {

namespace {

namespace fs = std::filesystem;

fs::path script_path(const std::string& script) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "adaptsph" / script;
    if (fs::exists(installed)) return installed;
  }
  return fs::path(ADAPTSPH_SOURCE_DIR) / "tools" / "plot" / script;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

}  // namespace

std::string run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  const char* python_env = std::getenv("ADAPTSPH_PYTHON");
  const std::string python = python_env && *python_env ? python_env : "/usr/bin/python3";
  const fs::path path = script_path(script);
  if (!fs::exists(path)) return path.string() + " does not exist";
  if (!fs::exists(python)) return python + " does not exist";
  std::string cmd = shell_quote(python) + " " + shell_quote(path.string());
  for (const auto& a : args) cmd += " " + shell_quote(a);
  std::cout.flush();
  if (std::system(cmd.c_str()) == 0) return "";
  return python + " could not draw it (needs matplotlib: apt install python3-matplotlib; set ADAPTSPH_PYTHON to use "
                  "another interpreter)";
}

}  // namespace adaptsph::cli
