#pragma once

namespace tdoa {

// The library's version, "MAJOR.MINOR.PATCH".
const char* version();

}  // namespace tdoa
