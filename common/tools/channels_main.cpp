// Prints the channel table (fg/common/channels.hpp) as markdown, the form docs/ARCHITECTURE.md holds.
#include <cstdio>

#include "fg/common/channels.hpp"

int main() {
  std::fputs(fg::channels::markdown_table().c_str(), stdout);
  return 0;
}
