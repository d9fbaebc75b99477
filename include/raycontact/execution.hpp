#pragma once
/// Layer `execution`: policy tags (seq, par), the range loop they dispatch, the SIMD path.
#include "execution/policy.hpp"
#include "execution/simd.hpp"
#include "execution/thread_pool.hpp"
