// Runs a tool of the package as a user would, from a shell: its exit status and what it printed
// (stdout and stderr together). For the tests of classify_bag, emulate_bag and the others.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace reflection_classifier {
namespace testing {

struct ToolResult {
  int status;
  std::string output;
};

inline ToolResult runTool(const std::string& command) {
  ToolResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  char buffer[512];
  while (pipe && fgets(buffer, sizeof(buffer), pipe)) r.output += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// emulate_bag on `world_file` into `bag`: `scans` scans, with `extra` options.
inline ToolResult emulateBag(const std::string& tools_dir, const std::string& world_file,
                             const std::string& bag, int scans, const std::string& extra) {
  return runTool(tools_dir + "/emulate_bag " + world_file + " " + bag + " --scans " +
                 std::to_string(scans) + " " + extra);
}

}  // namespace testing
}  // namespace reflection_classifier
