// Test runner for every suite. The memory-leak detector is on, so a test that
// allocates and does not free fails.
#include <CppUTest/CommandLineTestRunner.h>

int main(int argc, char** argv) { return CommandLineTestRunner::RunAllTests(argc, argv); }
