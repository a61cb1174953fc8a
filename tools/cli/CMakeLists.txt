# The command-line argument cursor shared by mwdctl and mwd-sim (header-only).
add_library(mwd_cli_args INTERFACE)
mwd_export_headers(mwd_cli_args HEADERS cli_args.hpp)
