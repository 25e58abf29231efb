#include "cli/command.h"

#include <iostream>

#include "cli/output_paths.h"
#include "framework/error.h"
#include "framework/file_io.h"
#include "framework/json_file.h"

namespace autorig::cli {

std::string exit_codes_help() {
  return "Exit codes:\n"
         "  0  success\n"
         "  1  usage error: the command line is wrong\n"
         "  2  invalid input: a template, guides or mesh file is wrong (the message names the "
         "file\n"
         "     and the place in it)\n"
         "  3  cannot write the output file; nothing is left half-written\n"
         "  4  internal error: an unexpected failure in autorig (please report it)\n"
         "Errors are printed as one line, \"autorig: error: ...\", on stderr.";
}

Input load_input(const std::string& template_path, const std::string& guides_path) {
  const nlohmann::json document = read_json_file(template_path);
  // A skeleton file read as a template would only get "unknown key 'axes'".
  if (document.is_object() && document.contains("format") &&
      document["format"] == "autorig-skeleton")
    throw Error(template_path, "/format",
                "this is a skeleton file (\"format\": \"autorig-skeleton\", as `autorig build` "
                "writes), not a rig template: its joints are already placed, so there is nothing "
                "to check or build. Skin a mesh to it with `autorig skin --rig " +
                    template_path +
                    " --mesh MESH -o OUT.glb`, or give the template it was built from");
  Input input{load_template_json(document, template_path), std::nullopt};
  if (!guides_path.empty()) input.guides = load_guides(guides_path);
  return input;
}

void write_output(const std::string& path, const std::string& text) {
  if (path == "-") {
    print(text);
    return;
  }
  refuse_output_read_as_input(path);
  write_file_atomically(path, text);
}

void print(const std::string& text) {
  std::cout << text;
  std::cout.flush();
  if (!std::cout)
    throw OutputError("<standard output>", "", "cannot write (a closed pipe or a full disk?)");
}

}  // namespace autorig::cli
