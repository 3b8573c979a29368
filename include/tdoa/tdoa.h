// The whole public API of tdoa.
#pragma once

#include <tdoa/best_fit.h>
#include <tdoa/compare.h>
#include <tdoa/configuration.h>
#include <tdoa/errors.h>
#include <tdoa/far_field.h>
#include <tdoa/far_field_calibration.h>
#include <tdoa/far_field_refine.h>
#include <tdoa/instance.h>
#include <tdoa/instance_io.h>
#include <tdoa/minimal.h>
#include <tdoa/minimal_cases.h>
#include <tdoa/result.h>
#include <tdoa/refine.h>
#include <tdoa/result_io.h>
#include <tdoa/search.h>
#include <tdoa/simulate.h>
#include <tdoa/verify.h>
#include <tdoa/version.h>
