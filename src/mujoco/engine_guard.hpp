#pragma once
// MuJoCo's error and warning handlers, and the guarded call through which safetwist enters
// MuJoCo (internal to src/mujoco).
//
// Why a longjmp. MuJoCo reports an internal error (mju_error: a stack overflow in
// mj_stackAlloc, an allocation failure in mj_makeData, ...) by calling the global
// mju_user_error handler, and without one it writes MUJOCO_LOG.TXT into the working
// directory, prints "Press Enter to exit", waits on stdin and calls exit(1). If the user
// handler returns, MuJoCo carries on after the error: mj_stackAlloc (read from the
// disassembly of 2.2.2, the version this was first written for) then hands out the memory
// beyond the end of its stack, so returning is not safe; MuJoCo's sources say as much for
// every version since ("error handlers are expected to not return (longjmp or exit)"). A C++
// exception would have to unwind through MuJoCo's C frames, which C does not promise to support. So
// the handler longjmps back to the guardedCall() that entered MuJoCo on this thread: MuJoCo's
// frames are C (nothing to destroy), and guardedCall() runs the call through a function whose frame
// holds no object with a non-trivial destructor, which is what makes the longjmp defined in C++
// ([csetjmp.syn]). The mjData of that call is left mid-computation: its owner must treat it
// as failed (MujocoPlant refuses to step again; MujocoModel resets its stack mark).
//
// Warnings (mju_user_warning) are swallowed: MuJoCo also counts them per mjData
// (mjData::warning[type].number), and the owners report those counts.
//
// An error outside any guardedCall() (none is known: mj_loadXML installs its own
// thread-local handler while it compiles, and every other call of safetwist's goes through
// guardedCall()) cannot return either: the handler prints the message on stderr and aborts.
//
// Thread safety: the handlers are installed once per process (std::call_once) and read only
// thread-local state, so any number of threads may run guarded calls on their own mjData.

#include <cstddef>
#include <type_traits>

namespace safetwist::mujoco::detail {

/// Installs MuJoCo's user error and warning handlers (once per process; thread-safe).
/// guardedCall() calls it; the loaders call it before mj_loadXML, so that nothing MuJoCo
/// reports is printed or written to MUJOCO_LOG.TXT.
void installEngineHandlers() noexcept;

/// The longest MuJoCo message kept (longer ones are cut).
inline constexpr std::size_t kEngineMessageSize = 512;

/// Runs call(context), which calls MuJoCo, with this thread's error target set. Returns
/// true if it returned normally; false if MuJoCo reported an error inside it, with the
/// message (NUL-terminated, at most kEngineMessageSize - 1 characters) in `message`.
/// `call` must not hold objects with non-trivial destructors in its own frame (a longjmp
/// leaves it). Nests (the innermost call is the target). Allocation-free, noexcept.
bool guardedCall(void (*call)(void* context), void* context,
                 char (&message)[kEngineMessageSize]) noexcept;

/// guardedCall() for a lambda whose captures are pointers or references (taken by value:
/// trivially copyable and destructible), e.g. guarded(message, [m, d] { mj_step(m, d); }).
template <class F>
bool guarded(char (&message)[kEngineMessageSize], F f) noexcept {
  static_assert(std::is_trivially_destructible_v<F>, "a longjmp may leave the lambda's frame");
  return guardedCall([](void* context) { (*static_cast<F*>(context))(); }, static_cast<void*>(&f),
                     message);
}

}  // namespace safetwist::mujoco::detail
