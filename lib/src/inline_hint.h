/* Internal to lib/src: inlining hints for gcc and clang (empty for other compilers, where only
 * the speed or the stack depth of the ECU build changes, never a result).
 *   RATTLE_ALWAYS_INLINE  a small helper on a hot path that -Os would otherwise call;
 *   RATTLE_NOINLINE       a helper whose locals must not join its caller's frame, where that
 *                         frame stays on the stack across a deep call (the stack bound of lib,
 *                         docs/reports/target.txt). */
#ifndef RATTLE_INLINE_HINT_H
#define RATTLE_INLINE_HINT_H

#if defined(__GNUC__) || defined(__clang__)
#define RATTLE_ALWAYS_INLINE __attribute__((always_inline))
#define RATTLE_NOINLINE      __attribute__((noinline))
#else
#define RATTLE_ALWAYS_INLINE
#define RATTLE_NOINLINE
#endif

#endif /* RATTLE_INLINE_HINT_H */
