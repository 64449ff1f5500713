// bench_startup's first baseline: the start of a C++ program that links nothing but libstdc++.
#include <iostream>
int main() { return std::cout ? 0 : 1; }
