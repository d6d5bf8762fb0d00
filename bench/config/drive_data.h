#pragma once
// Reads the drive data file (plant/params/drives.yaml, or another of the same schema) into SI drive
// parameters. The file's numbers are in catalogue units (mNm, rpm, gcm^2, mH), each key naming its unit.
// Every error is a ConfigError "FILE:LINE:COL: key.path: message".
//
// Schema: motors / gearheads / encoders / linkages are maps of named parts; drives.{knee, ankle_pf,
// ankle_ie} name one part of each kind: {motor, gearhead, linkage, encoder}.

#include <filesystem>
#include <string>

#include <legbench/plant/drive_parameters.h>

namespace legbench::config {

// The text of plant/params/drives.yaml, compiled into the binary (bench/CMakeLists.txt).
extern const char* const kEmbeddedDriveData;
// What errors in the embedded file call it.
inline constexpr const char* kEmbeddedDriveDataName = "plant/params/drives.yaml (built in)";

plant::DriveSet parse_drive_data(const std::string& yaml_text, const std::string& display_name);
plant::DriveSet load_drive_data(const std::filesystem::path& path);  // errors name the path as given
// The built-in drive data (parsed once; a bad built-in file throws ConfigError on first use).
const plant::DriveSet& default_drive_data();

}  // namespace legbench::config
