#pragma once
// ROBOSOLVE_ASAN: built with AddressSanitizer (GCC defines __SANITIZE_ADDRESS__, Clang answers __has_feature).
// Its allocator ignores the program break, and its leak check runs at the normal exit.
#if defined(__SANITIZE_ADDRESS__)
#define ROBOSOLVE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ROBOSOLVE_ASAN 1
#endif
#endif
