# lcm-gen 1.3.1 declares message constants as `static const T NAME = v;` inside the class, with no
# out-of-class definition: any use that binds them to a reference (EXPECT_EQ, std::min, std::max) fails to
# link. Rewriting them as `static constexpr` makes them inline variables (C++17): same values, same
# layout, no definition needed. Applied to the generated header in the build tree only.
file(READ "${HEADER}" text)
string(REGEX REPLACE "static const ([a-z0-9_]+ +[A-Z0-9_]+ = )" "static constexpr \\1" text "${text}")
file(WRITE "${HEADER}" "${text}")
