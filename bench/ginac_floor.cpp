// The start-up floor of any program built on GiNaC: it links GiNaC, CLN and GMP as robosolve does
// (static, with robosolve's heap in 2 MB pages: apps/robosolve/heap_pages.cpp) and makes one symbol, so its cost is the kernel's exec plus the libraries' static start-up
// (GiNaC registers its classes and functions, CLN its number types). bench/sympy_anchor.py times it beside
// /bin/true and robosolve: no robosolve command can cost less than this.
#include <cstdio>

#include <ginac/ginac.h>

int main() {
  GiNaC::symbol x("x");
  std::puts(x.get_name().c_str());
  return 0;
}
