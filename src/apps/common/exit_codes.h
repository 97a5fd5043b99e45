// Exit statuses of every glint subcommand. Listed in `glint --help` and the README.
#pragma once

namespace glint::exit_code {

constexpr int kOk = 0;             // success; for diff: no visible change
constexpr int kDiffChanged = 1;    // diff: changed beyond --threshold
constexpr int kError = 2;          // bad input, unreadable file, failed render or write
constexpr int kUsage = 3;          // bad command line
constexpr int kBatchPartial = 4;   // thumb/turntable: some inputs failed, others succeeded
constexpr int kDiffWarn = 5;       // diff: changed beyond --warn but within --threshold

}  // namespace glint::exit_code
