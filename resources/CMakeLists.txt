# What the installed program carries besides its binaries: the icon (SVG, plus PNGs rendered
# from it at build time), the .desktop entry, and demo data made at build time by lidarmap-cli
# from the built-in simulator (deterministic: the same files on every build).
find_package(Qt5 5.15 REQUIRED COMPONENTS Svg)

add_executable(lidarmap_render_icon render_icon.cpp)
target_link_libraries(lidarmap_render_icon PRIVATE Qt5::Gui Qt5::Svg)

set(LIDARMAP_ICON_SVG ${CMAKE_CURRENT_SOURCE_DIR}/lidarmap.svg)
set(LIDARMAP_ICON_SIZES 32 48 64 128 256)
set(icon_pngs)
foreach(size IN LISTS LIDARMAP_ICON_SIZES)
  set(png ${CMAKE_CURRENT_BINARY_DIR}/icons/${size}x${size}/lidarmap.png)
  add_custom_command(OUTPUT ${png}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/icons/${size}x${size}
    COMMAND lidarmap_render_icon ${LIDARMAP_ICON_SVG} ${png} ${size}
    DEPENDS lidarmap_render_icon ${LIDARMAP_ICON_SVG}
    COMMENT "Rendering the ${size}x${size} icon" VERBATIM)
  list(APPEND icon_pngs ${png})
  install(FILES ${png} DESTINATION share/icons/hicolor/${size}x${size}/apps)
endforeach()
install(FILES ${LIDARMAP_ICON_SVG} DESTINATION share/icons/hicolor/scalable/apps)
install(FILES ${PROJECT_SOURCE_DIR}/installer/lidarmap.desktop DESTINATION share/applications)

# Demo data (share/lidarmap/demo): 30 s of the simulated lab tour (open it in the window, or map
# it with lidarmap-cli), 20 s facing the simulated wall at 1 m (for the wall RMSE check), and the
# lab map made from the tour (import it as a static layer, or load it with a map_server).
set(demo ${CMAKE_CURRENT_BINARY_DIR}/demo)
set(demo_files ${demo}/lab.bag ${demo}/wall.bag ${demo}/lab_map.yaml ${demo}/lab_map.pgm)
add_custom_command(OUTPUT ${demo_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${demo}
  COMMAND lidarmap-cli simulate --world lab --duration 30 --seed 1 --no-telegrams
          --out ${demo}/lab.bag
  COMMAND lidarmap-cli simulate --world wall --duration 20 --seed 1 --no-telegrams
          --out ${demo}/wall.bag
  COMMAND lidarmap-cli map --input ${demo}/lab.bag --map ${demo}/lab_map.yaml
  DEPENDS lidarmap-cli
  COMMENT "Making the demo data (simulated lab and wall recordings, lab map)" VERBATIM)
add_custom_target(lidarmap_resources ALL DEPENDS ${icon_pngs} ${demo_files})
install(FILES ${demo_files} ${CMAKE_CURRENT_SOURCE_DIR}/demo/README.txt
        DESTINATION share/lidarmap/demo)
