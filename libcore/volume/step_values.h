#pragma once
//! \file Parsing the values of volseg's steps: whole numbers and decimals, strictly (the whole text,
//! no trailing characters), with the option's name in the error.

#include <string>
#include <vector>

namespace core {

//! \throw UsageError "OPTION wants WHAT, got 'TEXT'" when `text` is not a whole number
int parse_whole(const std::string& text, const std::string& option, const std::string& what);
//! \throw UsageError when `text` is not a finite decimal number
double parse_decimal(const std::string& text, const std::string& option, const std::string& what);
//! "a,b,c" into its parts (an empty text gives one empty part).
std::vector<std::string> split_commas(const std::string& text);

}  // namespace core
