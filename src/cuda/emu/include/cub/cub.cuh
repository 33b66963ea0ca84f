#pragma once
// Stand-in for <cub/cub.cuh> on the emulated CUDA device: the device-wide algorithms it provides.
#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>
#include <cub/device/device_scan.cuh>
#include <cub/device/device_select.cuh>
