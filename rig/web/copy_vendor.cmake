# Copies uPlot's browser files (if npm installed them) into the web root's vendor/ folder.
foreach(f uPlot.iife.min.js uPlot.min.css)
  if(EXISTS ${SRC}/${f})
    file(COPY ${SRC}/${f} DESTINATION ${DST})
  endif()
endforeach()
