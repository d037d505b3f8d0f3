// A multibody source including an algorithm header: must not compile (the test
// layers_refuse_upward_includes expects the header not to be found).
#include "postcapture/algorithm/dynamics.hpp"
