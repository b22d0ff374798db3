#pragma once

namespace odamot {

// ceil(a / b) for a >= 0 and b >= 1. The usual (a + b - 1) / b overflows for
// sizes near INT_MAX, which a fuzzed message can carry (found in flow_t:
// fuzz/corpus/lcm_messages/flow-size-overflow-crash).
constexpr int ceilDiv(int a, int b) { return a / b + (a % b != 0 ? 1 : 0); }

}  // namespace odamot
