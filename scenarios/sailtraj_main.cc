#include <iostream>
int main() { std::cout << "sailtraj\n"; return 0; }
