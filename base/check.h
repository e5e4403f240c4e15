// File: base/check.h
//
// CTXRL_CHECK* abort the process with a message when an invariant that only a programming
// error can break does not hold (shape mismatches inside the engine, an index out of range,
// backward before forward). They stay on in optimised builds. Errors that bad input can cause
// are returned as absl::Status instead (see base/status_macros.h).
//
//   CTXRL_CHECK(ptr != nullptr) << "no tape for " << name;
//   CTXRL_CHECK_EQ(a.dim(1), b.dim(0)) << "MatMul: lhs " << a.ShapeString() << " rhs " << ...;
//
// The streamed message is only evaluated when the check fails.
#ifndef CTXRL_BASE_CHECK_H_
#define CTXRL_BASE_CHECK_H_

#include <sstream>
#include <string>

namespace ctxrl::internal {

// Collects the streamed message and aborts in its destructor.
class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition);
  CheckFailure(const CheckFailure&) = delete;
  CheckFailure& operator=(const CheckFailure&) = delete;
  [[noreturn]] ~CheckFailure();

  std::ostream& stream() { return stream_; }

 private:
  std::ostringstream stream_;
};

// Makes `cond ? (void)0 : Voidify() & stream` well-formed.
struct Voidify {
  void operator&(std::ostream&) {}
};

template <typename A, typename B>
std::string BinaryCheckMessage(const A& a, const B& b, const char* op_text) {
  std::ostringstream out;
  out << "(" << a << " " << op_text << " " << b << ") ";
  return out.str();
}

}  // namespace ctxrl::internal

#define CTXRL_CHECK(condition)                                                        \
  (condition) ? (void)0                                                                \
              : ::ctxrl::internal::Voidify() &                                         \
                    ::ctxrl::internal::CheckFailure(__FILE__, __LINE__, #condition).stream()

#define CTXRL_INTERNAL_CHECK_OP(op, a, b)                                                  \
  ((a)op(b)) ? (void)0                                                                     \
             : ::ctxrl::internal::Voidify() &                                              \
                   ::ctxrl::internal::CheckFailure(__FILE__, __LINE__, #a " " #op " " #b)  \
                           .stream()                                                       \
                       << ::ctxrl::internal::BinaryCheckMessage((a), (b), #op)

#define CTXRL_CHECK_EQ(a, b) CTXRL_INTERNAL_CHECK_OP(==, a, b)
#define CTXRL_CHECK_NE(a, b) CTXRL_INTERNAL_CHECK_OP(!=, a, b)
#define CTXRL_CHECK_LT(a, b) CTXRL_INTERNAL_CHECK_OP(<, a, b)
#define CTXRL_CHECK_LE(a, b) CTXRL_INTERNAL_CHECK_OP(<=, a, b)
#define CTXRL_CHECK_GT(a, b) CTXRL_INTERNAL_CHECK_OP(>, a, b)
#define CTXRL_CHECK_GE(a, b) CTXRL_INTERNAL_CHECK_OP(>=, a, b)

#endif  // CTXRL_BASE_CHECK_H_
