#include "pipeline/output_files.h"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "core/common/error.h"

namespace hgpt::pipeline {

void MakeParentDirectories(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) throw InputError(path, "cannot create the folder " + parent.string() + " (" + ec.message() + ")");
}

void WriteTextFile(const std::string& path, const std::string& text) {
  MakeParentDirectories(path);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, "cannot create file");
  out << text;
  out.close();
  if (!out) throw InputError(path, "write error");
}

}  // namespace hgpt::pipeline
