#pragma once
// ROBOSOLVE_INSTRUMENTED: a build whose runtime checks the process (sanitizers, the fuzzer). CMake defines
// it for ROBOSOLVE_SANITIZE and ROBOSOLVE_FUZZ builds; a sanitized build gets it however it was made (GCC
// defines __SANITIZE_ADDRESS__, Clang answers __has_feature). Such a process ends normally (leak checks
// run at exit) and keeps malloc's own heap (the sanitizers' allocator ignores the program break).
#if !defined(ROBOSOLVE_INSTRUMENTED)
#if defined(__SANITIZE_ADDRESS__)
#define ROBOSOLVE_INSTRUMENTED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define ROBOSOLVE_INSTRUMENTED 1
#endif
#endif
#endif
