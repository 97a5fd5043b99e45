# glint inspect: end-to-end runs on real assets (facts from ../shared/assets/MANIFEST.md
# and the assets' own accessor counts) and on the broken fixtures in tests/data/import
# (each named after the problem it reproduces; see its README.md). Paths are spelled
# with ${GLINT_SHARED_ASSETS} / ${PROJECT_SOURCE_DIR} directly, as in pose_tests.cmake.
# Regexes keep '[' and ']' balanced: an unbalanced bracket would merge CMake list items.
set(_data ${PROJECT_SOURCE_DIR}/tests/data/import)
set(_assets ${GLINT_SHARED_ASSETS})

# --- real assets --------------------------------------------------------------------

# DamagedHelmet: one primitive of 15452 triangles, five 2048x2048 textures (base colour
# and emissive sRGB, the others linear), no warnings.
glint_cli_test(NAME inspect_damaged_helmet_json NEEDS_ASSETS
  ARGS inspect ${_assets}/DamagedHelmet/glTF-Binary/DamagedHelmet.glb --json
  REGEX "\"triangles\": 15452," "\"meshes\": 1," "\"materials\": 1," "\"width\": 2048"
        "\"colorspace\": \"sRGB\"" "\"colorspace\": \"linear\"" "\"warnings\": \\[\\]"
        "\"bounds\": {\n +\"max\": \\[")

glint_cli_test(NAME inspect_damaged_helmet_text NEEDS_ASSETS
  ARGS inspect ${_assets}/DamagedHelmet/glTF-Binary/DamagedHelmet.glb
  REGEX "triangles   15452 drawn at rest" "14556 vertices, 15452 triangles"
        "textures    5\n" "2048x2048 sRGB" "warnings    0")

# InterpolationTest: nine animations, one channel each, every path x interpolation.
glint_cli_test(NAME inspect_interpolation_test_text NEEDS_ASSETS
  ARGS inspect ${_assets}/InterpolationTest/glTF-Binary/InterpolationTest.glb
  REGEX "animations  9\n" "\"Step Scale\": [0-9.]+ s, 1 channel\\(s\\) \\(1 scale\\) STEP"
        "\"CubicSpline Rotation\": [0-9.]+ s, 1 channel\\(s\\) \\(1 rotation\\) CUBICSPLINE"
        "\"Linear Translation\": [0-9.]+ s, 1 channel\\(s\\) \\(1 translation\\) LINEAR"
  FAIL_REGEX "animations  [0-8]\n")

glint_cli_test(NAME inspect_interpolation_test_json NEEDS_ASSETS
  ARGS inspect ${_assets}/InterpolationTest/glTF/InterpolationTest.gltf --json
  REGEX "\"name\": \"CubicSpline Translation\"" "\"interpolations\": \\[\n +\"CUBICSPLINE\"\n +\\]"
        "\"interpolations\": \\[\n +\"STEP\"\n +\\]" "\"channels_by_path\": {\n +\"rotation\": 1"
        "\"duration\": 1\\.6"
  FAIL_REGEX "\"channels\": [02-9]")

# Skins: CesiumMan and RiggedFigure 19 joints, SimpleSkin 2; four influences each.
glint_cli_test(NAME inspect_cesium_man_json NEEDS_ASSETS
  ARGS inspect ${_assets}/CesiumMan/glTF-Binary/CesiumMan.glb --json
  REGEX "\"skins\": 1," "\"joints\": 19," "\"influences_per_vertex\": 4,"
        "\"channels_by_path\": {\n +\"rotation\": [0-9]+,\n +\"scale\": [0-9]+,\n +\"translation\": [0-9]+"
        "\"warnings\": \\[\\]")

glint_cli_test(NAME inspect_rigged_figure_text NEEDS_ASSETS
  ARGS inspect ${_assets}/RiggedFigure/glTF/RiggedFigure.gltf
  REGEX "skins       1\n" "19 joints, up to 4 influences per vertex")

glint_cli_test(NAME inspect_simple_skin_text NEEDS_ASSETS
  ARGS inspect ${_assets}/SimpleSkin/glTF-Embedded/SimpleSkin.gltf
  REGEX "2 joints" "no normals \\(flat\\)" "materials   0\n")

# Morph targets: SimpleMorph 2 (positions only), AnimatedMorphCube 2 in every form.
glint_cli_test(NAME inspect_simple_morph_json NEEDS_ASSETS
  ARGS inspect ${_assets}/SimpleMorph/glTF/SimpleMorph.gltf --json
  REGEX "\"morph_targets\": 2," "\"channels_by_path\": {\n +\"weights\": 1")

glint_cli_test(NAME inspect_morph_cube_quantized_json NEEDS_ASSETS
  ARGS inspect ${_assets}/AnimatedMorphCube/glTF-Quantized/AnimatedMorphCube.gltf --json
  REGEX "\"morph_targets\": 2," "\"triangles\": 12,"
        "\"extensionsRequired\": \\[\n +\"KHR_mesh_quantization\"\n +\\]"
        "\"name\": \"KHR_mesh_quantization\",\n +\"note\": \"[^\"]*\",\n +\"required\": true,\n +\"supported\": true"
        "\"warnings\": \\[\\]")

# Cameras: one perspective and one orthographic camera.
glint_cli_test(NAME inspect_cameras_text NEEDS_ASSETS
  ARGS inspect ${_assets}/Cameras/glTF-Embedded/Cameras.gltf
  REGEX "cameras     2\n" "\\[0\\] \"\": perspective" "\\[1\\] \"\": orthographic")

# LightsPunctualLamp: five point lights (1.5 .. 180); KHR_materials_transmission is
# rendered (its factor is shown), so no warning calls it unsupported.
glint_cli_test(NAME inspect_lights_punctual_lamp_json NEEDS_ASSETS
  ARGS inspect ${_assets}/LightsPunctualLamp/glTF/LightsPunctualLamp.gltf --json
  REGEX "\"lights\": 5," "\"intensity\": 180\\.0" "\"intensity\": 1\\.5"
        "\"type\": \"point\"" "\"textures\": 7," "\"transmissionFactor\": 1\\.0"
  FAIL_REGEX "\"type\": \"(spot|directional)\"" "unsupported.*KHR_materials_transmission")

# MultiUVTest: the emissive texture reads TEXCOORD_1.
glint_cli_test(NAME inspect_multi_uv_json NEEDS_ASSETS
  ARGS inspect ${_assets}/MultiUVTest/glTF-Binary/MultiUVTest.glb --json
  REGEX "\"texcoord_sets\": 2," "\"cameras\": 1,")

# SimpleSparseAccessor: the sparse POSITION accessor loads (12 triangles, no warning).
glint_cli_test(NAME inspect_sparse_accessor_json NEEDS_ASSETS
  ARGS inspect ${_assets}/SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf --json
  REGEX "\"triangles\": 12," "\"warnings\": \\[\\]")

# The same box in three containers reports the same facts.
foreach(_form glTF/BoxTextured.gltf glTF-Binary/BoxTextured.glb glTF-Embedded/BoxTextured.gltf)
  string(REGEX REPLACE "[/.]" "_" _n "${_form}")
  glint_cli_test(NAME inspect_box_textured_${_n} NEEDS_ASSETS
    ARGS inspect ${_assets}/BoxTextured/${_form}
    REGEX "triangles   12 drawn at rest" "256x256 sRGB" "warnings    0")
endforeach()

# Duck, float and quantized: same triangle count, one camera.
foreach(_form glTF/Duck.gltf glTF-Quantized/Duck.gltf)
  string(REGEX REPLACE "[/.]" "_" _n "${_form}")
  glint_cli_test(NAME inspect_duck_${_n} NEEDS_ASSETS
    ARGS inspect ${_assets}/Duck/${_form} --json
    REGEX "\"triangles\": 4212," "\"cameras\": 1," "\"warnings\": \\[\\]")
endforeach()

# --- failures: exit 2 (exit_codes.h kError), message on stderr ------------------------

glint_cli_test(NAME inspect_missing_file EXPECT_EXIT 2
  ARGS inspect does_not_exist.gltf
  REGEX "glint inspect: does_not_exist\\.gltf: cannot open: No such file or directory; the asset cannot be loaded")

glint_cli_test(NAME inspect_truncated_glb EXPECT_EXIT 2
  ARGS inspect ${_data}/truncated_glb.glb
  REGEX "truncated_glb\\.glb: GLB file is truncated: header says 384 bytes, file has 374; the asset cannot be loaded"
  FAIL_REGEX "\"triangles\"")

glint_cli_test(NAME inspect_not_gltf EXPECT_EXIT 2
  ARGS inspect ${_data}/not_gltf.gltf --json
  REGEX "not_gltf\\.gltf: not valid glTF JSON" "the asset cannot be loaded"
  FAIL_REGEX "\"triangles\"")

glint_cli_test(NAME inspect_empty_file EXPECT_EXIT 2
  ARGS inspect ${_data}/empty_file.gltf
  REGEX "empty_file\\.gltf: file is empty; the asset cannot be loaded")

glint_cli_test(NAME inspect_directory EXPECT_EXIT 2
  ARGS inspect ${_data}
  REGEX "is a directory")

glint_cli_test(NAME inspect_glb_wrong_magic EXPECT_EXIT 2
  ARGS inspect ${_data}/glb_wrong_magic.glb
  REGEX "glb_wrong_magic\\.glb: not a GLB file \\(wrong magic\\)")

glint_cli_test(NAME inspect_glb_version_1 EXPECT_EXIT 2
  ARGS inspect ${_data}/glb_version_1.glb
  REGEX "glb_version_1\\.glb: GLB version 1 is not supported")

glint_cli_test(NAME inspect_glb_bin_chunk_first EXPECT_EXIT 2
  ARGS inspect ${_data}/glb_bin_chunk_first.glb
  REGEX "glb_bin_chunk_first\\.glb: GLB first chunk is not JSON \\(chunks out of order\\)")

glint_cli_test(NAME inspect_json_nesting_too_deep EXPECT_EXIT 2
  ARGS inspect ${_data}/json_nesting_too_deep.gltf
  REGEX "json_nesting_too_deep\\.gltf: JSON nesting is deeper than the limit of 64")

glint_cli_test(NAME inspect_required_extension_unsupported EXPECT_EXIT 2
  ARGS inspect ${_data}/required_extension_unsupported.gltf
  REGEX "required_extension_unsupported\\.gltf: extensionsRequired: requires unsupported extension\\(s\\) EXT_glint_test_unknown; the asset cannot be loaded")

glint_cli_test(NAME inspect_usage_no_file EXPECT_EXIT 3
  ARGS inspect
  REGEX "FILE is required")

# --- damaged but loadable: exit 0, the diagnostic among the warnings ------------------

glint_cli_test(NAME inspect_used_extensions_unsupported
  ARGS inspect ${_data}/used_extensions_unsupported.gltf --json
  REGEX "\"warnings\": \\[\n +\"used_extensions_unsupported\\.gltf: extensionsUsed: unsupported or partly supported extension\\(s\\) EXT_glint_test_unknown_a, EXT_glint_test_unknown_b; [^\"]*\"\n +\\]"
        "\"triangles\": 1,")

glint_cli_test(NAME inspect_accessor_past_buffer_view
  ARGS inspect ${_data}/accessor_past_buffer_view.gltf
  REGEX "accessor_past_buffer_view\\.gltf: meshes\\[0\\]\\.primitives\\[0\\]\\.attributes\\.POSITION: accessor 0 reads past the end of bufferView 0 \\(needs 48 bytes, has 36\\); primitive skipped"
        "1 primitive\\(s\\), 1 skipped" "triangles   1 drawn at rest")

glint_cli_test(NAME inspect_index_not_below_vertex_count
  ARGS inspect ${_data}/index_not_below_vertex_count.gltf --json
  REGEX "index_not_below_vertex_count\\.gltf: meshes\\[0\\]\\.primitives\\[0\\]\\.indices: index value 7 at position 2 is not below the vertex count 3; primitive skipped"
        "\"triangles\": 0,")

glint_cli_test(NAME inspect_data_uri_bad_base64
  ARGS inspect ${_data}/data_uri_bad_base64.gltf
  REGEX "data_uri_bad_base64\\.gltf: buffers\\[0\\]\\.uri: data: URI: invalid base64 character at offset 4; data using it is skipped")

glint_cli_test(NAME inspect_uri_escapes_folder
  ARGS inspect ${_data}/uri_escapes_folder/uri_escapes_folder.gltf
  REGEX "uri_escapes_folder\\.gltf: buffers\\[0\\]\\.uri: uri '\\.\\./triangle\\.glb' resolves outside the asset's folder; refused"
        "triangles   0 drawn at rest")

glint_cli_test(NAME inspect_triangle_glb
  ARGS inspect ${_data}/triangle.glb --json
  REGEX "\"triangles\": 1," "\"warnings\": \\[\\]"
        "\"max\": \\[\n +1\\.0,\n +1\\.0,\n +0\\.0\n +\\]")
