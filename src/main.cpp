#include "lvsim/cli/app.hpp"

int main(int argc, char** argv) { return lvsim::runCli(argc, argv); }
