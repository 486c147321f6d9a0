// The translation unit that builds the test executables' shared precompiled header
// (tests/CMakeLists.txt, SAILTRAJ_TEST_PCH); it has no code of its own.
