/**
 * @file afText.h
 * @brief Numbers in the cores' messages, written one way, and a file's bytes read one way.
 */
#pragma once

#include <string>
#include <vector>

namespace af
{
/// `value` in fixed notation with `digits` decimals ("2.95" for 2.9512 and 2).
std::string Fixed(double value, int digits = 2);

/// The whole file at `path` into `bytes`; false with "cannot open '<path>'" in `error` when it
/// cannot be opened.
bool ReadFileBytes(const std::string& path, std::vector<unsigned char>& bytes, std::string& error);
} // namespace af
