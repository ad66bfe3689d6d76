/**
 * @file afText.h
 * @brief Numbers in the cores' messages, written one way.
 */
#pragma once

#include <string>

namespace af
{
/// `value` in fixed notation with `digits` decimals ("2.95" for 2.9512 and 2).
std::string Fixed(double value, int digits = 2);
} // namespace af
