#pragma once
/// Layer `execution`: policy tags (seq, par) and the range loop they dispatch.
#include "execution/policy.hpp"
#include "execution/thread_pool.hpp"
