# cmake -DINPUT=file -DOUTPUT=header -DNAME=symbol -P EmbedText.cmake
# Writes `inline constexpr char NAME[]` holding INPUT's text (a raw string literal).
file(READ "${INPUT}" text)
string(FIND "${text}" ")strata_embed\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter )strata_embed\"")
endif()
file(WRITE "${OUTPUT}.new" "// Generated from ${INPUT} by cmake/EmbedText.cmake; do not edit.\n#pragma once\ninline constexpr char ${NAME}[] = R\"strata_embed(${text})strata_embed\";\n")
file(COPY_FILE "${OUTPUT}.new" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.new")
