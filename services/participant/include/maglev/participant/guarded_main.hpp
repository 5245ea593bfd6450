#pragma once
// The error handling every maglev process shares: a bad command line or scenario exits 4 with
// what was wrong (nothing has started), anything else exits 1 with its message.

#include <functional>
#include <string_view>

namespace maglev::participant {

int guarded_main(std::string_view program, const std::function<int()>& body);

}  // namespace maglev::participant
