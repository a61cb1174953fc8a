# text: text formats written the same way everywhere (the JSON writer, its
# numbers, UTC times). The standard library only.
add_library(mwd_text STATIC json_writer.cpp json_number.cpp utc_time.cpp errno_text.cpp)
add_library(mwd::text ALIAS mwd_text)
mwd_export_headers(mwd_text)
