#include "engine_guard.hpp"

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include <mujoco/mujoco.h>

namespace safetwist::mujoco::detail {
namespace {

// Where this thread's innermost guardedCall() waits for an error. Trivially destructible,
// as a longjmp requires.
struct ErrorTarget {
  std::jmp_buf jump;
  char* message;
  ErrorTarget* outer;
};

thread_local ErrorTarget* t_target = nullptr;

// MuJoCo 4's messages span lines ("mj_stackAlloc: out of memory, ...\n  max = ..."): kept
// on one, each line break and the indentation after it becoming "; ".
void copyMessage(char* to, const char* from) noexcept {
  if (from == nullptr) from = "(no message)";
  std::size_t n = 0;
  for (const char* c = from; *c != '\0' && n + 1 < kEngineMessageSize; ++c) {
    if (*c != '\n') {
      to[n++] = *c;
      continue;
    }
    while (c[1] == ' ' || c[1] == '\n') ++c;
    if (c[1] == '\0') break;
    for (const char* sep = "; "; *sep != '\0' && n + 1 < kEngineMessageSize; ++sep) to[n++] = *sep;
  }
  to[n] = '\0';
}

// mju_user_error: never returns (see the header).
void onEngineError(const char* message) {
  ErrorTarget* target = t_target;
  if (target == nullptr) {
    std::fprintf(stderr, "safetwist: MuJoCo error outside a guarded call: %s\n",
                 message ? message : "(no message)");
    std::abort();
  }
  copyMessage(target->message, message);
  std::longjmp(target->jump, 1);
}

// mju_user_warning: counted by MuJoCo in mjData::warning; nothing to print or log.
void onEngineWarning(const char* /*message*/) {}

std::once_flag g_handlers_installed;

// setjmp and the call in a frame of their own, with nothing but trivially destructible
// locals; `target` lives in the caller, so nothing here changes between setjmp and longjmp.
bool callWithTarget(ErrorTarget& target, void (*call)(void*), void* context) noexcept {
  if (setjmp(target.jump) != 0) return false;
  call(context);
  return true;
}

}  // namespace

void installEngineHandlers() noexcept {
  // std::call_once may throw std::system_error only where the platform's once primitive
  // fails; the handlers are two pointer stores, so a failure there is fatal anyway.
  std::call_once(g_handlers_installed, [] {
    mju_user_error = onEngineError;
    mju_user_warning = onEngineWarning;
  });
}

bool guardedCall(void (*call)(void* context), void* context,
                 char (&message)[kEngineMessageSize]) noexcept {
  installEngineHandlers();
  ErrorTarget target{};
  target.message = message;
  target.outer = t_target;
  t_target = &target;
  const bool returned = callWithTarget(target, call, context);
  t_target = target.outer;
  if (returned) message[0] = '\0';
  return returned;
}

}  // namespace safetwist::mujoco::detail
