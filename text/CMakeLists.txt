# text: text formats written the same way everywhere. The standard library only.
add_library(mwd_text STATIC errno_text.cpp utc_time.cpp json_writer.cpp)
add_library(mwd::text ALIAS mwd_text)
mwd_export_headers(mwd_text)
