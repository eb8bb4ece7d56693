# Fetches the npm package `bunny` (the Stanford bunny as positions and cells) into PREFIX with npm.
# Run as: cmake -DNPM=<npm> -DPREFIX=<dir> -DVERSION=<x.y.z> -P fetch_bunny.cmake
# Without network the bunny is skipped with a warning (make_assets then reports it missing); nothing of
# Node runs in the product: make_assets parses the package's data file in C++.
if(NOT NPM)
  message(WARNING "npm not found: the bunny asset cannot be fetched (install Debian's npm)")
  return()
endif()
file(MAKE_DIRECTORY ${PREFIX})
execute_process(
  COMMAND ${NPM} install --prefix ${PREFIX} --no-save --no-package-lock --no-audit --no-fund
          --ignore-scripts bunny@${VERSION}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
if(NOT rc EQUAL 0 OR NOT EXISTS ${PREFIX}/node_modules/bunny/index.js)
  message(WARNING "npm install bunny@${VERSION} failed (${rc}): ${err}")
endif()
