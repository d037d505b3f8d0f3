# postcapture_layer(name [lower layers...]): the OBJECT library pc_<name> of
# cpp/src/<name>/*.cpp. Its headers are seen through a folder of its own in the
# build tree, holding links to them only:
#   postcapture/<name>/  -> cpp/include/postcapture/<name>  (public: "postcapture/<name>/x.hpp")
#   <name>/              -> cpp/src/<name>                  (internal: "<name>/x.hpp")
# A layer compiles against its own folder and those of the layers it links, so a
# header of a layer above it is not found.
set(POSTCAPTURE_LAYERS "")
function(postcapture_layer name)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cpp/src/${name}/*.cpp)
  if(sources)
    add_library(pc_${name} OBJECT ${sources})
    set(scope PUBLIC)
    target_compile_options(pc_${name} PRIVATE -Wall -Wextra)
  else()  # headers only
    add_library(pc_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  set(view ${PROJECT_BINARY_DIR}/layers/${name})
  file(MAKE_DIRECTORY ${view}/postcapture)
  if(EXISTS ${PROJECT_SOURCE_DIR}/cpp/include/postcapture/${name})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/cpp/include/postcapture/${name} ${view}/postcapture/${name} SYMBOLIC)
  endif()
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/cpp/src/${name} ${view}/${name} SYMBOLIC)
  target_include_directories(pc_${name} ${scope} ${view})
  list(TRANSFORM ARGN PREPEND pc_)
  target_link_libraries(pc_${name} ${scope} ${ARGN})
  set(POSTCAPTURE_LAYERS ${POSTCAPTURE_LAYERS} pc_${name} PARENT_SCOPE)
endfunction()
