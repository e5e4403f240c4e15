#include "base/check.h"

#include <cstdio>
#include <cstdlib>

namespace ctxrl::internal {

CheckFailure::CheckFailure(const char* file, int line, const char* condition) {
  stream_ << file << ":" << line << ": CHECK failed: " << condition << " ";
}

CheckFailure::~CheckFailure() {
  // stderr is unbuffered: the message is out before abort() raises SIGABRT
  std::fprintf(stderr, "%s\n", stream_.str().c_str());
  std::abort();
}

}  // namespace ctxrl::internal
