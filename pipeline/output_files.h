#pragma once
// Writing the app's output files: the folders above a file are made first,
// and every failure is an InputError naming the file (hgptrack prints it as
// "hgptrack: error: PATH: ..." and exits non-zero).

#include <string>

namespace hgpt::pipeline {

// Creates the folders above `path` (a file about to be written); nothing
// when it has none or they exist.
void MakeParentDirectories(const std::string& path);

// Writes `text` to `path` (bytes as given), making its folders first.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace hgpt::pipeline
