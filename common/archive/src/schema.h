// Applying the schema steps to a file (private to the library).
#pragma once

#include <vector>

#include "dart/archive/archive.h"
#include "sqlite.h"

namespace dart::archive {

// Brings the file from its PRAGMA user_version to the last step, one transaction per step.
// Throws for a newer version or an SQLite file that is not an archive.
void Migrate(const sql::Db& db, const std::vector<Migration>& steps);

}  // namespace dart::archive
