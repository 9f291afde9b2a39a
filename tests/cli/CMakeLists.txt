# The brdfkit CLI as a user runs it: exit codes (0 pass, 1 a check failed, 2 bad input) and
# messages that name the file and the key.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
set(M ${CMAKE_SOURCE_DIR}/data/materials)
set(BAD ${CMAKE_CURRENT_SOURCE_DIR}/bad)
set(BK $<TARGET_FILE:brdfkit>)

function(cli_test name code regex)
  add_test(NAME cli.${name} COMMAND ${EXPECT} ${code} ${regex} ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS quick)
endfunction()

# OpenImageIO (260 shared libraries, 0.55 s to load) is a module loaded only where an image is
# read: the CLI does not link it
add_test(NAME cli.links_no_openimageio COMMAND sh -c
         "if ldd '${BK}' | grep OpenImageIO; then exit 1; fi; ldd '${BK}' | wc -l")
set_tests_properties(cli.links_no_openimageio PROPERTIES LABELS quick)
# a mistyped command is named, with the nearest command (issue 33, item 5)
cli_test(unknown_command_suggests 2 "unknown command 'chek'. did you mean 'check'\\?" -- ${BK} chek x.json)
cli_test(unknown_command_lists 2 "unknown command 'frobnicate'. the commands are check, eval" -- ${BK} frobnicate)
cli_test(help_usage_names_brdfkit 0 "Usage: brdfkit check \\[OPTIONS\\] FILE" -- ${BK} help check)
# a file of the wrong kind is named by its content, with what the command takes (issue 33, item 4)
cli_test(wrong_kind_astm 2 "cayman.astm: not a material JSON: it is an ASTM E1392 table .measured data.. .eval. takes a material JSON" -- ${BK} eval ${CMAKE_SOURCE_DIR}/data/measured/cayman.astm --wi 0,0,1 --wo 0,0,1)
cli_test(wrong_kind_hdf5 2 "gold-paint.h5: not a material JSON: it is an HDF5 file" -- ${BK} eval ${CMAKE_SOURCE_DIR}/data/nbrdf/gold-paint.h5 --wi 0,0,1 --wo 0,0,1)
cli_test(wrong_kind_text 2 "README.md: not a material JSON: it is a text file .Markdown, say.. .check. takes a material JSON or a measured table" -- ${BK} check ${CMAKE_SOURCE_DIR}/README.md)
add_test(NAME cli.render_json_stdout COMMAND ${CMAKE_COMMAND} -DBK=${BK} -DOUT=${OUT}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/render_json.cmake)
set_tests_properties(cli.render_json_stdout PROPERTIES LABELS quick)
# a table's negative energies beside finite_nonnegative's pass: the table says why (issue 33, item 6)
cli_test(check_table_says_out_of_gamut 1 "1409 non-negative measurements with a negative channel after conversion to linear sRGB" -- ${BK} check ${CMAKE_SOURCE_DIR}/data/measured/cayman.astm)
cli_test(check_passes 0 "all checks as expected" -- ${BK} check ${M}/gold_beckmann_smith.json --samples 20000)
cli_test(check_many 0 "white_diffuse" -- ${BK} check ${M}/lambert_white.json ${M}/copper_v_cavity.json --samples 20000)
cli_test(check_anisotropic_expected 0 "isotropy +anisotropic \\(isotropy not expected\\)" -- ${BK} check ${M}/brushed_aluminium.json --samples 20000)
cli_test(check_notes_schlick_fails 1 "reciprocity +FAIL" -- ${BK} check ${M}/course_notes/notes_schlick_n_dot_wo.json --samples 20000)
cli_test(check_notes_pi_fails 1 "energy +FAIL" -- ${BK} check ${M}/course_notes/notes_pi_denominator.json --samples 20000)
cli_test(check_skip 0 "reciprocity +skipped" -- ${BK} check ${M}/course_notes/notes_schlick_n_dot_wo.json --skip reciprocity --skip energy --skip chi2 --samples 20000)
# A check decides from its interval (issue 38, part 3): an estimate far below 1 passes at the first
# look whatever the resolution asked for (at fcff06e this ran 69.5 s and said inconclusive); a
# white V-cavity lobe (E = 1 - 1.1e-6) straddles 1 + 1e-6 at the default resolution and is
# decided at a finer one; a skipped check is counted apart from the ones as expected.
# the check table writes each criterion out, with the value +- sigma and the margin in sigma
# (issue 33, item 6)
cli_test(check_criterion_band 0 "white_furnace +pass +0\\.9999[0-9]* \\+- [0-9.e-]+ +\\|x - 1\\| \\+ 3 sigma <= 1e-05 +[0-9.]+ sigma" -- ${BK} check ${M}/brushed_aluminium.json)
cli_test(check_criterion_p 0 "chi2 +pass +[0-9.]+ +p >= 0\\.00334451 +-" -- ${BK} check ${M}/brushed_aluminium.json)
cli_test(check_criterion_energy 0 "energy +pass +0\\.92[0-9]* \\+- [0-9.e-]+ +E \\+ [0-9.]+ sigma <= 1\\.000001 +[0-9.e+]+ sigma" -- ${BK} check ${M}/brushed_aluminium.json)
# check's progress line (issue 33, item 8), and glsl --max-error's and render --sweep's: on a
# terminal one line rewritten in place, with the time left; nothing where stderr is not a
# terminal, nor with --quiet (script(1) makes the terminal)
find_program(SCRIPT_PTY script)
if(SCRIPT_PTY)
  cli_test(check_progress_on_a_terminal 0 "check 2/9: gold_ggx\\.json: reciprocity, about [0-9]+ s left" -- ${SCRIPT_PTY} -qec "${BK} check ${M}/gold_ggx.json" /dev/null)
  cli_test(check_progress_quiet 0 "all checks as expected" "s left" -- ${SCRIPT_PTY} -qec "${BK} check --quiet ${M}/gold_ggx.json" /dev/null)
  # the same for glsl --max-error (one step per material) and render --sweep (one per light)
  cli_test(glsl_prune_progress_on_a_terminal 0 "glsl --max-error 2/2: floor, about [0-9]+ s left" -- ${SCRIPT_PTY} -qec "${BK} glsl --scene sphere_point --max-error 0.02 -o ${OUT}/sp_progress.frag" /dev/null)
  cli_test(glsl_prune_progress_quiet 0 "pruning within max error" "glsl --max-error [0-9]" -- ${SCRIPT_PTY} -qec "${BK} glsl --scene sphere_point --max-error 0.02 --quiet -o ${OUT}/sp_progress.frag" /dev/null)
  cli_test(render_sweep_progress_on_a_terminal 0 "render --sweep 2/3: light 80 deg from the camera, about [0-9]+ s left" -- ${SCRIPT_PTY} -qec "${BK} render sphere_point --samples-out ${OUT}/sweep_progress.csv --sweep 3" /dev/null)
  cli_test(render_sweep_progress_quiet 0 "wrote .*sweep_progress.csv" "render --sweep [0-9]" -- ${SCRIPT_PTY} -qec "${BK} render sphere_point --samples-out ${OUT}/sweep_progress.csv --sweep 3 --quiet" /dev/null)
endif()
cli_test(check_no_progress_in_a_pipe 0 "all checks as expected" "s left|check [0-9]+/" -- ${BK} check ${M}/gold_ggx.json)
cli_test(glsl_prune_no_progress_in_a_pipe 0 "pruning within max error" "glsl --max-error [0-9]" -- ${BK} glsl --scene sphere_point --max-error 0.02 -o ${OUT}/sp_pipe.frag)
cli_test(render_sweep_no_progress_in_a_pipe 0 "wrote .*sweep_pipe.csv" "render --sweep [0-9]" -- ${BK} render sphere_point --samples-out ${OUT}/sweep_pipe.csv --sweep 3)
cli_test(check_far_below_one_passes 0 "9 as expected, 0 not, 1 skipped" -- ${BK} check ${M}/red_plastic.json --sigma 1e-7)
cli_test(check_inconclusive 1 "INCONCLUSIVE: an interval straddles the bound at theta = 15, 30, 45, 60 deg" -- ${BK} check ${CMAKE_CURRENT_SOURCE_DIR}/white_v_cavity.json --samples 20000)
cli_test(check_inconclusive_decided_finer 0 "energy +pass" -- ${BK} check ${CMAKE_CURRENT_SOURCE_DIR}/white_v_cavity.json --samples 20000 --sigma 1e-7)
cli_test(check_skips_counted_apart 0 "7 as expected, 0 not, 3 skipped" -- ${BK} check ${M}/multi_lobe/two_lobe_lacquer.json --samples 20000)
cli_test(check_gaussian_beckmann_smith_energy_fails 1 "energy +FAIL" -- ${BK} check ${CMAKE_CURRENT_SOURCE_DIR}/gaussian_beckmann_smith.json --samples 20000)
# Neural-BRDF networks (data/nbrdf): checked as a BRDF (not reciprocal: phi_d spans [0, 2 pi)
# in training), tabulated, fitted directly
set(NB ${CMAKE_SOURCE_DIR}/data/nbrdf)
cli_test(check_nbrdf_not_reciprocal 1 "reciprocity +FAIL" -- ${BK} check ${NB}/aluminium.h5 --skip energy --samples 20000)
cli_test(measure_nbrdf 0 "wrote .*valid samples" -- ${BK} measure ${NB}/dark-red-paint.h5 --grid astm-like -o ${CMAKE_CURRENT_BINARY_DIR}/nbrdf.astm)
cli_test(fit_nbrdf 0 "over 909696 samples \\(good fit" -- ${BK} fit ${NB}/dark-red-paint.h5)
cli_test(nbrdf_not_hdf5 2 "not_hdf5.h5: byte 1: not an HDF5 file" -- ${BK} check ${BAD}/not_hdf5.h5)
# a file on which libhdf5 itself faults (fuzz.nbrdf found it): bad input, exit 2, not signal 11
cli_test(nbrdf_libhdf5_fault 2 "h5dread_segfault.h5: libhdf5 failed on it \\(killed by signal" -- ${BK} fit ${CMAKE_SOURCE_DIR}/tests/data/fuzz/nbrdf/h5dread_segfault.h5)
cli_test(missing_file 2 "nonexistent.json: cannot open" -- ${BK} check ${BAD}/nonexistent.json)
cli_test(unknown_key 2 "unknown_key.json: key \"roughness\": unknown key" -- ${BK} check ${BAD}/unknown_key.json)
cli_test(negative_alpha 2 "negative_alpha.json: key \"alpha\": expected a number in \\[1e-4, 100\\], found -0.1" -- ${BK} check ${BAD}/negative_alpha.json)
cli_test(wrong_type 2 "wrong_type.json: key \"fresnel.eta\": expected a number or an array \\[r, g, b\\], found the string" -- ${BK} eval ${BAD}/wrong_type.json --wi 0,0,1 --wo 0,0,1)
cli_test(missing_key 2 "missing_key.json: key \"masking\": missing" -- ${BK} albedo ${BAD}/missing_key.json --theta-o 10)
cli_test(invalid_json 2 "invalid_json.json: byte [0-9]+: invalid JSON" -- ${BK} check ${BAD}/invalid_json.json)
cli_test(bad_option 2 "samples" -- ${BK} check ${M}/lambert_white.json --samples abc)
cli_test(no_command 2 "Usage: brdfkit .*SUBCOMMAND" -- ${BK})
# several specular lobes (data/materials/multi_lobe): checked, evaluated lobe by lobe, exported
# as GLSL (each further lobe a function the material's adds), rendered (raster against the CPU
# reference) and pruned lobe by lobe
# (lobe 2 by hand: h = n, D = 1 / (pi 0.35^2) = 2.59845, G = 1, F = 0.04 + 0.96 (1 - 0.95783)^5
#  = 0.0400001, cos_i = cos_o = 0.95783: ks D G F / (4 cos^2) = ks x 0.0283232)
cli_test(check_two_lobes 0 "all checks as expected" -- ${BK} check ${M}/multi_lobe/two_lobe_lacquer.json --samples 20000)
cli_test(eval_two_lobes 0 "lobe 2: specular = \\(0\\.0141615[0-9]*, 0\\.00708079[0-9]*, 0\\.00566463[0-9]*\\)" -- ${BK} eval ${M}/multi_lobe/two_lobe_lacquer.json --wi 0,0.3,1 --wo 0,-0.3,1)
cli_test(glsl_two_lobes 0 "f \\+= bk_two_lobe_lacquer_lobe2\\(wi, wo\\)" -- ${BK} glsl ${M}/multi_lobe/two_lobe_lacquer.json)
cli_test(render_two_lobes 0 "image check \\(every covered pixel within its own tolerance\\): pass" -- ${BK} render sphere_env --width 96 --height 72 --compare --material ${M}/multi_lobe/two_lobe_lacquer.json)
cli_test(render_two_lobes_pruned 0 "applied ball \\(faint_second_lobe\\): drop specular lobe 2" -- ${BK} glsl --scene ${CMAKE_CURRENT_SOURCE_DIR}/two_lobe_scene.json --max-error 0.02 -o ${OUT}/two_lobe_pruned.frag)
cli_test(eval_terms 0 "D = .*G = .*F = " -- ${BK} eval ${M}/gold_beckmann_smith.json --wi 0.3,0,1 --wo -0.2,0.1,1)
cli_test(eval_zero_direction 2 "--wi: the direction must be finite and non-zero" -- ${BK} eval ${M}/gold_beckmann_smith.json --wi 0,0,0 --wo 0,0,1)
cli_test(eval_json 0 "\"schema\": \"brdfkit.eval/1\"" -- ${BK} eval ${M}/lambert_white.json --wi 0,0,1 --wo 0,1,1 --json)
cli_test(albedo_lambert 0 "R  0.8 \\+- " -- ${BK} albedo ${M}/lambert_white.json --theta-o 40)
cli_test(albedo_json 0 "\"std_error\"" -- ${BK} albedo ${M}/gold_beckmann_smith.json --theta-o 60 --json)
cli_test(help 0 "check" -- ${BK} help check)
cli_test(help_lists_commands 0 "render +Rasterize a scene" -- ${BK} help)
cli_test(version 0 "brdfkit 0" -- ${BK} --version)

add_test(NAME cli.check_json COMMAND ${CMAKE_COMMAND} -DBRDFKIT=${BK} -DMATERIAL=${M}/red_plastic.json
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_json.cmake)
set_tests_properties(cli.check_json PROPERTIES LABELS quick)

set(OUT ${CMAKE_CURRENT_BINARY_DIR})
# render says why it cannot draw a network, and what to do instead
cli_test(wrong_kind_render_network 2 "gold-paint.h5: not a material JSON: it is an HDF5 file .a Neural-BRDF network is one.. .render --material. takes a material JSON: the raster draws analytic materials through their GLSL, and brdfkit has no GLSL for measured data or a network. fit one and render the fit .brdfkit fit FILE --lobes 2 -o fit.json" -- ${BK} render sphere_point --material ${CMAKE_SOURCE_DIR}/data/nbrdf/gold-paint.h5 -o ${OUT}/net_render.exr)
# measure -> check -> fit -> check, through files as a user runs it
cli_test(measure_astm 0 "wrote .*valid samples" -- ${BK} measure ${M}/red_plastic.json --grid astm-like --noise 0.01 -o ${OUT}/rp.astm)
set_tests_properties(cli.measure_astm PROPERTIES FIXTURES_SETUP rp_astm)
# Under the sanitizers the two MERL tables that the CLI fits keep a tenth of their bins
# (--missing 0.9: about 1e5 of 1.1e6): each fit still goes through every stage, and its
# parameters still fall in the ranges asserted below (measured in Release: gold eta_r 0.2226,
# k_g 2.462; the lacquer's lobe 2 ks 0.5000, 0.2500, 0.2000). The Release suite fits every bin.
if(BRDFKIT_SANITIZE)
  set(MERL_THIN --missing 0.9)
else()
  set(MERL_THIN)
endif()
cli_test(measure_merl 0 "valid bins of 1458000" -- ${BK} measure ${M}/gold_beckmann_smith.json --grid merl --noise 0.01 --max-theta 85 ${MERL_THIN} -o ${OUT}/gold.binary)
set_tests_properties(cli.measure_merl PROPERTIES FIXTURES_SETUP gold_merl)
cli_test(wrong_kind_merl 2 "gold.binary: not a material JSON: it is a MERL .binary table" -- ${BK} measure ${OUT}/gold.binary -o ${OUT}/not_written.astm)
set_tests_properties(cli.wrong_kind_merl PROPERTIES FIXTURES_REQUIRED gold_merl)
cli_test(check_merl 0 "isotropy +skipped" -- ${BK} check ${OUT}/gold.binary --sigma 1e-3)
set_tests_properties(cli.check_merl PROPERTIES FIXTURES_REQUIRED gold_merl)
# per-channel Fresnel: gold's template gives n and k as [r, g, b], so the fit recovers each
# channel's n and k (1% noise; truth eta 0.2211 / 0.4283 / 1.3319, k 3.2154 / 2.4599 / 1.8693;
# the calibrated within-sigma recovery is FitRoundTrip.PerChannelConductors..., this is the CLI)
cli_test(fit_merl_per_channel_nk 0 "eta_r = 0\\.2[12][0-9]* \\+- [0-9.e-]*, eta_g = 0\\.4[23][0-9]* \\+- [0-9.e-]*, eta_b = 1\\.3[23][0-9]* \\+- [0-9.e-]*, k_r = 3\\.2[0-9]* \\+- [0-9.e-]*, k_g = 2\\.4[56][0-9]* \\+- [0-9.e-]*, k_b = 1\\.8[67][0-9]* \\+- " -- ${BK} fit ${OUT}/gold.binary --model ${M}/gold_beckmann_smith.json -o ${OUT}/gold_fit.json)
set_tests_properties(cli.fit_merl_per_channel_nk PROPERTIES FIXTURES_REQUIRED gold_merl FIXTURES_SETUP gold_fit)
# the default template (exact dielectric Fresnel) on the same gold: the fit's ks (~2.7) makes the
# material reflect more than it receives near grazing; exit 1, and the summary names the cause
cli_test(fit_merl_dielectric_on_metal 1 "likely cause: ks = [0-9.]+ > 1 with a Fresnel factor that reaches 1 at grazing" -- ${BK} fit ${OUT}/gold.binary --model cook-torrance -o ${OUT}/gold_dielectric_fit.json)
set_tests_properties(cli.fit_merl_dielectric_on_metal PROPERTIES FIXTURES_REQUIRED gold_merl)
# two specular lobes: the lacquer (a GGX clear coat over a broad Beckmann lobe) measured on the
# MERL grid at 1% noise and fitted with its own structure (truth: kd 0.18 / 0.05 / 0.03, lobe 1
# ks 0.9 alpha 0.06 eta 1.5, lobe 2 ks 0.5 / 0.25 / 0.2 alpha 0.35 f0 0.04; the calibrated
# recovery is FitRoundTrip.TwoLobesRecoverEveryParameterOfBoth); --lobes 2 adds a second lobe
# of the template's form; --lobes must agree with a template's own lobes
cli_test(measure_merl_two_lobes 0 "valid bins of 1458000" -- ${BK} measure ${M}/multi_lobe/two_lobe_lacquer.json --grid merl --noise 0.01 ${MERL_THIN} -o ${OUT}/lacquer.binary)
set_tests_properties(cli.measure_merl_two_lobes PROPERTIES FIXTURES_SETUP lacquer_merl)
cli_test(fit_two_lobes 0 "lobe 2: ks = \\(0\\.(49|50)[0-9]* \\+- [0-9.e-]*, 0\\.2[45][0-9]* \\+- [0-9.e-]*, 0\\.(19|20)[0-9]* \\+- [0-9.e-]*\\)" -- ${BK} fit ${OUT}/lacquer.binary --model ${M}/multi_lobe/two_lobe_lacquer.json -o ${OUT}/lacquer_fit.json)
cli_test(fit_lobes_2 0 "lacquer_cook_torrance_2lobes: cook_torrance beckmann .*lobe 2: cook_torrance beckmann" -- ${BK} fit ${OUT}/lacquer.binary --lobes 2)
cli_test(fit_lobes_disagree 2 "--lobes 1: the template .*two_lobe_lacquer.json has 2 lobes" -- ${BK} fit ${OUT}/lacquer.binary --lobes 1 --model ${M}/multi_lobe/two_lobe_lacquer.json)
cli_test(fit_lobes_lambert 2 "--lobes: a Lambert template has no specular lobe" -- ${BK} fit ${OUT}/lacquer.binary --lobes 2 --model lambert)
cli_test(fit_lobes_range 2 "--lobes" -- ${BK} fit ${OUT}/lacquer.binary --lobes 3)
set_tests_properties(cli.fit_two_lobes cli.fit_lobes_2 cli.fit_lobes_disagree cli.fit_lobes_lambert cli.fit_lobes_range PROPERTIES FIXTURES_REQUIRED lacquer_merl)
# a dense table's fit draws the slices and the scatter (gnuplot), both non-empty PNGs
add_test(NAME cli.fit_merl_figures COMMAND sh -c
         "for f in '${OUT}/gold_fit_residual_slices.png' '${OUT}/gold_fit_residual_scatter.png'; do head -c 8 \"$f\" | od -An -tx1 | grep -q '89 50 4e 47' || { echo \"not a PNG: $f\"; exit 1; }; done")
set_tests_properties(cli.fit_merl_figures PROPERTIES LABELS quick FIXTURES_REQUIRED gold_fit)
cli_test(check_astm 0 "energy by measured incidence" -- ${BK} check ${OUT}/rp.astm)
set_tests_properties(cli.check_astm PROPERTIES FIXTURES_REQUIRED rp_astm)
cli_test(fit_astm 0 "good fit" "warning: .* (bound|grid step|no error bar)" -- ${BK} fit ${OUT}/rp.astm --model ${M}/red_plastic.json -o ${OUT}/rp_fit.json)
set_tests_properties(cli.fit_astm PROPERTIES FIXTURES_REQUIRED rp_astm FIXTURES_SETUP rp_fit)
# GGX through measure and fit: gold_ggx measured on the ASTM-like grid with 1% noise, fitted with
# its own structure as the template, recovers alpha 0.25; the built-in "ggx" template names it
cli_test(measure_ggx_astm 0 "wrote .*valid samples" -- ${BK} measure ${M}/gold_ggx.json --grid astm-like --noise 0.01 -o ${OUT}/gold_ggx.astm)
set_tests_properties(cli.measure_ggx_astm PROPERTIES FIXTURES_SETUP ggx_astm)
cli_test(fit_ggx_closed_loop 0 "alpha = 0\\.2[45]" "poor fit|fair fit" -- ${BK} fit ${OUT}/gold_ggx.astm --model ${M}/gold_ggx.json)
set_tests_properties(cli.fit_ggx_closed_loop PROPERTIES FIXTURES_REQUIRED ggx_astm)
# gold's eta and k per channel over an ASTM-like grid's few theta_d: the fit is good, and says
# which sigmas are no error bars (issue 38, part 1: fit.hpp, SigmaDrift), marking them in the
# summary; a plastic's sigmas all hold (no warning)
cli_test(fit_sigma_no_error_bar 0 "warning: the sigmas of .*k_b \\([0-9.]+x[^)]*\\).* are no error bars: J\\^T J formed again at the ends of a profile, 2 sigma away" -- ${BK} fit ${OUT}/gold_ggx.astm --model ${M}/gold_ggx.json)
cli_test(fit_sigma_no_error_bar_marked 0 "k_b = [0-9.]+ \\+- [0-9.e-]+ \\[drifts [0-9.]+x\\]" -- ${BK} fit ${OUT}/gold_ggx.astm --model ${M}/gold_ggx.json)
set_tests_properties(cli.fit_sigma_no_error_bar_marked PROPERTIES FIXTURES_REQUIRED ggx_astm)
set_tests_properties(cli.fit_sigma_no_error_bar PROPERTIES FIXTURES_REQUIRED ggx_astm)
cli_test(fit_ggx_template 0 "rp_ggx: cook_torrance ggx smith_correlated" -- ${BK} fit ${OUT}/rp.astm --model ggx)
set_tests_properties(cli.fit_ggx_template PROPERTIES FIXTURES_REQUIRED rp_astm)
cli_test(fit_output_checks 0 "all checks as expected" -- ${BK} check ${OUT}/rp_fit.json --samples 20000)
set_tests_properties(cli.fit_output_checks PROPERTIES FIXTURES_REQUIRED rp_fit)
add_test(NAME cli.fit_json_block COMMAND ${CMAKE_COMMAND} -DFILE=${OUT}/rp_fit.json -DIMAGE=${OUT}/rp_fit_residual
         -P ${CMAKE_CURRENT_SOURCE_DIR}/fit_json.cmake)
set_tests_properties(cli.fit_json_block PROPERTIES LABELS quick FIXTURES_REQUIRED rp_fit)
cli_test(fit_retro_poor 0 "poor fit" -- ${BK} fit ${CMAKE_SOURCE_DIR}/data/measured/retro-gray-tape.dat --model cook-torrance --starts 2)
# fits that end at a limit say so: acryl_blue at eta's upper bound, cayman beside the alpha grid's floor
cli_test(fit_flags_eta_at_bound 0 "warning: eta = 10 is at its upper bound 10" -- ${BK} fit ${CMAKE_SOURCE_DIR}/data/measured/acryl_blue.astm --model cook-torrance)
cli_test(fit_flags_alpha_grid_floor 0 "warning: alpha = 0.0059[0-9]* is within one grid step of the start grid's floor 0.005" -- ${BK} fit ${CMAKE_SOURCE_DIR}/data/measured/cayman.astm --model cook-torrance)
cli_test(fit_bad_model 2 "--model: unknown model template" -- ${BK} fit ${CMAKE_SOURCE_DIR}/data/measured/cayman.astm --model phong)
cli_test(fit_bad_data 2 "unknown data format" -- ${BK} fit ${M}/gold_beckmann_smith.json)
cli_test(measure_bad_ext 2 "the merl grid is written as MERL .binary" -- ${BK} measure ${M}/gold_beckmann_smith.json --grid merl -o ${OUT}/x.csv)
cli_test(measure_bad_grid 2 "random:N needs a positive integer" -- ${BK} measure ${M}/gold_beckmann_smith.json --grid random:x -o ${OUT}/x.csv)
cli_test(check_truncated_merl 2 "bad.binary: byte 13: truncated" -- ${BK} check ${BAD}/bad.binary)
cli_test(check_garbage_astm 2 "garbage.astm: line 1: expected a header line" -- ${BK} check ${BAD}/garbage.astm)
cli_test(import_list 0 "gold-metallic-paint" -- ${BK} import ${CMAKE_SOURCE_DIR}/data/published_fits/ngan_cooktorrance.fit --list)
cli_test(import_one 0 "\"denominator\": \"4\"" -- ${BK} import ${CMAKE_SOURCE_DIR}/data/published_fits/ngan_cooktorrance.fit gold-metallic-paint)
cli_test(import_low_one 0 "\"eta\": 2.15363" -- ${BK} import ${CMAKE_SOURCE_DIR}/data/published_fits/low_cooktorrance_E2.fit alum-bronze)
cli_test(import_low_list 0 "white-marble" -- ${BK} import ${CMAKE_SOURCE_DIR}/data/published_fits/low_cooktorrance_E2.fit --list)
cli_test(import_low_as_published 2 "--as-published: Loew's Beckmann D has no 1/pi" -- ${BK} import ${CMAKE_SOURCE_DIR}/data/published_fits/low_cooktorrance_E2.fit alum-bronze --as-published)
cli_test(import_unknown 2 "no material named" -- ${BK} import ${CMAKE_SOURCE_DIR}/data/published_fits/ngan_cooktorrance.fit unobtainium)

# glsl: the output as written is valid GLSL for each target; only the used terms are emitted
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
foreach(target 330 450 es300)
  add_test(NAME cli.glsl_valid_${target}
           COMMAND sh -c "\"$1\" glsl \"$2\" \"$3\" --target ${target} --interface uniforms -o \"$4\" && \"$5\" -S frag \"$4\""
                   sh ${BK} ${M}/gold_beckmann_smith.json ${M}/red_plastic.json ${OUT}/lib_${target}.glsl ${GLSLANG_VALIDATOR})
  set_tests_properties(cli.glsl_valid_${target} PROPERTIES LABELS quick)
endforeach()
cli_test(glsl_entry_points 0 "vec3 bk_gold_world\\(vec3 L, vec3 V, vec3 N, vec3 T, vec3 B\\)" -- ${BK} glsl ${M}/gold_beckmann_smith.json)
cli_test(glsl_only_used_terms 0 "bk_fresnel_conductor" "bk_lambert|bk_smith|bk_fresnel_dielectric|bk_fresnel_schlick|bk_erfc" -- ${BK} glsl ${M}/copper_v_cavity.json)
cli_test(glsl_brdf_explorer 0 "::begin parameters" -- ${BK} glsl ${M}/gold_beckmann_smith.json --format brdf)
cli_test(glsl_bad_target 2 "--target" -- ${BK} glsl ${M}/gold_beckmann_smith.json --target 120)
cli_test(glsl_bad_material 2 "negative_alpha.json: key \"alpha\"" -- ${BK} glsl ${BAD}/negative_alpha.json)

# render: built-in scenes, files, bad scenes, the sphere method through the fitter
cli_test(render_list 0 "sphere_point .*point light" -- ${BK} render --list)
cli_test(render_builtin 0 "wrote .*sp\\.exr and .*sp\\.png" -- ${BK} render sphere_point --width 96 --height 72 -o ${OUT}/sp.exr)
cli_test(render_compare 0 "raster vs reference: interior" -- ${BK} render sphere_env --width 96 --height 72 --compare)
# render --compare at a size other than the scene's own (issue 38, part 2: at fcff06e 640 x 480
# failed with an interior rel RMS of 9.43e-3 and a pixel 238 x its tolerance)
cli_test(render_compare_640 0 "image check \\(every covered pixel within its own tolerance\\): pass" -- ${BK} render sphere_point --width 640 --height 480 --compare)
# --compare with -o writes the difference image beside the render (issue 33, item 9)
cli_test(render_compare_error_image 0 "wrote .*cmp_error\\.png \\(relative error against the reference, false colour\\)" -- ${BK} render sphere_point --width 160 --height 120 --compare -o ${OUT}/cmp.exr)
cli_test(render_material_swap 0 "frame" -- ${BK} render material_grid --width 96 --height 72 --material ${M}/copper_v_cavity.json -o ${OUT}/grid_cu.exr)
cli_test(render_bad_scene 2 "bad_scene.json: key \"camera.fov_y\": expected a number in \\[0.01, 179\\]" -- ${BK} render ${BAD}/bad_scene.json -o ${OUT}/x.exr)
cli_test(render_bad_scene_material 2 "negative_alpha.json: key \"alpha\"" -- ${BK} render ${BAD}/scene_bad_material.json -o ${OUT}/x.exr)
cli_test(render_unknown 2 "neither a scene file nor a built-in scene" -- ${BK} render no_such_scene -o ${OUT}/x.exr)
cli_test(render_bad_ext 2 "written as EXR" -- ${BK} render sphere_point -o ${OUT}/x.png)
cli_test(render_samples_need_one_light 2 "exactly one light and no environment" -- ${BK} render sphere_env --samples-out ${OUT}/x.csv)
cli_test(render_samples 0 "BRDF samples from 4 image" -- ${BK} render ${CMAKE_CURRENT_SOURCE_DIR}/sphere_measure.json --sweep 4 --samples-out ${OUT}/sphere_samples.csv)
set_tests_properties(cli.render_samples PROPERTIES FIXTURES_SETUP sphere_samples)
cli_test(render_samples_fit 0 "good fit" -- ${BK} fit ${OUT}/sphere_samples.csv --model ${M}/red_plastic.json -o ${OUT}/sphere_fit.json)
set_tests_properties(cli.render_samples_fit PROPERTIES FIXTURES_REQUIRED sphere_samples)
# The sphere method with sweeps and a floor (issue 38, part 1): the light rises over the sphere,
# occluded pixels are left out and counted in the CSV header, and the fit from a moved template
# recovers the truth (at fcff06e: 37,774 of 51,632 samples f = 0, kd 0.158, RMS log ratio 577)
cli_test(render_samples_sweep 0 "BRDF samples from 8 image" -- ${BK} render sphere_point --samples-out ${OUT}/sp8.csv --sweep 8)
set_tests_properties(cli.render_samples_sweep PROPERTIES FIXTURES_SETUP sp8)
cli_test(render_samples_header 0 "rejected: [0-9]+ where the light is occluded .* [0-9]+ with cos theta_i below 0.05" -- grep -m1 "description" ${OUT}/sp8.csv)
cli_test(render_samples_sweep_fit 0 "alpha = 0\\.2 \\(" -- ${BK} fit ${OUT}/sp8.csv --model ${CMAKE_CURRENT_SOURCE_DIR}/red_plastic_moved.json -o ${OUT}/sp8_fit.json)
set_tests_properties(cli.render_samples_header cli.render_samples_sweep_fit PROPERTIES FIXTURES_REQUIRED sp8)
cli_test(render_samples_floor 0 "BRDF samples from 8 image" -- ${BK} render sphere_point --material ${CMAKE_CURRENT_SOURCE_DIR}/beckmann_plastic.json --samples-out ${OUT}/bp8.csv --sweep 8)
set_tests_properties(cli.render_samples_floor PROPERTIES FIXTURES_SETUP bp8)
# a camera's noise on the sphere method's samples, as measure --noise adds it; the CSV header says
# so; without --samples-out there is nothing to add it to
cli_test(render_samples_noise 0 "wrote .*sphere_noise.csv: [0-9]+ BRDF samples" -- ${BK} render sphere_point --samples-out ${OUT}/sphere_noise.csv --noise 0.01 --seed 7)
set_tests_properties(cli.render_samples_noise PROPERTIES FIXTURES_SETUP sphere_noise)
add_test(NAME cli.render_samples_noise_header COMMAND sh -c "grep -q '^# description: .*log-normal noise sigma 0.01 seed 7)' '${OUT}/sphere_noise.csv'")
set_tests_properties(cli.render_samples_noise_header PROPERTIES LABELS quick FIXTURES_REQUIRED sphere_noise)
cli_test(render_noise_needs_samples 2 "--noise needs --samples-out" -- ${BK} render sphere_point --noise 0.01 -o ${OUT}/noise_alone.exr)
cli_test(render_samples_floor_fit 0 "ks = \\(0\\.6 " -- ${BK} fit ${OUT}/bp8.csv --model ${CMAKE_CURRENT_SOURCE_DIR}/beckmann_plastic_moved.json -o ${OUT}/bp8_fit.json)
set_tests_properties(cli.render_samples_floor_fit PROPERTIES FIXTURES_REQUIRED bp8)
# A singular J^T J is underdetermined, exit 1 (issue 38, part 4): brushed aluminium's ks, eta and
# k per channel from one light position, where theta_d barely varies (the sigmas are not finite)
cli_test(render_samples_one_light_metal 0 "BRDF samples from 1 image" -- ${BK} render sphere_point --material ${M}/brushed_aluminium_ggx.json --width 200 --height 150 --samples-out ${OUT}/metal1.csv)
set_tests_properties(cli.render_samples_one_light_metal PROPERTIES FIXTURES_SETUP metal1)
cli_test(fit_singular_jtj_underdetermined 1 "UNDERDETERMINED: J\\^T J is singular at the optimum" "fewer constraints than unknowns" -- ${BK} fit ${OUT}/metal1.csv --model ${M}/brushed_aluminium_ggx.json -o ${OUT}/metal1_fit.json)
set_tests_properties(cli.fit_singular_jtj_underdetermined PROPERTIES FIXTURES_REQUIRED metal1)
cli_test(glsl_scene 0 "skipped: no environment" -- ${BK} glsl --scene sphere_point -o ${OUT}/sphere_point.frag)
# F82-tint in a scene, pruned (issue 34): lit from beside the camera, copper_f82's F82 curve is
# Schlick's within 3e-6 of the peak over the G-buffer, and the swap is applied; lit from behind
# (theta_d near grazing, where the tint's dip lies) the swap is measured and kept, for copper
# (0.044) and for a dark-edged metal (tint 0.2: 3.7)
cli_test(glsl_f82_pruned_front_lit 0 "applied copper \\(copper_f82\\): f82_tint Fresnel -> Schlick .f0 = F.0 degrees..  error [0-9.e-]+ " -- ${BK} glsl --scene ${CMAKE_CURRENT_SOURCE_DIR}/f82_scene_front.json --max-error 0.02 -o ${OUT}/f82_front.frag)
cli_test(glsl_f82_kept_back_lit 0 "kept +dark_edge: f82_tint Fresnel -> Schlick .f0 = F.0 degrees..  error [0-9.]+ .rms [0-9.]+. > max error" "applied" -- ${BK} glsl --scene ${CMAKE_CURRENT_SOURCE_DIR}/f82_scene_back.json --max-error 0.02 -o ${OUT}/f82_back.frag)
# material_grid's materials are keyed by their files' names, as the pruning report and the
# shader's functions show them (issue 33, item 8: they were m0 ... m7)
cli_test(glsl_grid_materials_named 0 "vec3 bk_m_gold_beckmann_smith_world\\(" "bk_m_m[0-7]" -- ${BK} glsl --scene material_grid)
cli_test(glsl_scene_max_error 0 "applied sphere \\(red_plastic\\): exact dielectric Fresnel -> Schlick" -- ${BK} glsl --scene sphere_point --max-error 0.02 -o ${OUT}/sphere_point_pruned.frag)
set_tests_properties(cli.glsl_scene_max_error PROPERTIES FIXTURES_SETUP pruned_frag)
add_test(NAME cli.glsl_scene_valid COMMAND ${GLSLANG_VALIDATOR} -S frag ${OUT}/sphere_point_pruned.frag)
set_tests_properties(cli.glsl_scene_valid PROPERTIES LABELS quick FIXTURES_REQUIRED pruned_frag)
# bad input leaves nothing behind
add_test(NAME cli.render_bad_input_writes_nothing
         COMMAND sh -c "rm -f \"$2\" \"$3\"; \"$1\" render \"$4\" -o \"$2\"; rc=$?; [ $rc -eq 2 ] && [ ! -e \"$2\" ] && [ ! -e \"$3\" ]"
                 sh ${BK} ${OUT}/nothing.exr ${OUT}/nothing.png ${BAD}/bad_scene.json)
set_tests_properties(cli.render_bad_input_writes_nothing PROPERTIES LABELS quick)

# Hostile input (issue 10): every reader fails with exit 2, naming the file and the place, and a
# failed run leaves every existing output as it was.
set(KEEPS ${CMAKE_CURRENT_SOURCE_DIR}/keeps.sh)
set(HOSTILE ${OUT}/hostile)
# make_nbrdf_variant: hostile copies of a network (a fourth Dense layer, weights x 1e30)
add_executable(make_nbrdf_variant make_nbrdf_variant.cpp)
target_link_libraries(make_nbrdf_variant PRIVATE PkgConfig::BRDFKIT_HDF5)
add_test(NAME cli.hostile_inputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_hostile.sh ${HOSTILE}
         ${CMAKE_SOURCE_DIR}/data/nbrdf/dark-red-paint.h5 $<TARGET_FILE:make_nbrdf_variant>)
set_tests_properties(cli.hostile_inputs PROPERTIES LABELS quick FIXTURES_SETUP hostile)
function(hostile_test name code regex)
  cli_test(${name} ${code} ${regex} ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED hostile)
endfunction()
hostile_test(deep_material_fit 2 "deep_fit.json: byte [0-9]+: JSON nested deeper than 64 levels" -- ${BK} check ${HOSTILE}/deep_fit.json)
hostile_test(deep_scene_material 2 "deep_scene.json: byte [0-9]+: JSON nested deeper than 64 levels" -- ${BK} render ${HOSTILE}/deep_scene.json -o ${OUT}/x.exr)
cli_test(json_number_overflow 2 "number_overflow.json: byte 28: the number 1e400 is outside the range of a double" -- ${BK} check ${BAD}/number_overflow.json)
cli_test(scene_number_overflow 2 "scene_number_overflow.json: byte [0-9]+: the number -1e400 is outside" -- ${BK} render ${BAD}/scene_number_overflow.json -o ${OUT}/x.exr)
cli_test(scene_uint_above_int64 2 "scene_huge_width.json: key \"camera.width\": expected an integer in \\[1, 8192\\], found 18446744073709551516" -- ${BK} render ${BAD}/scene_huge_width.json -o ${OUT}/x.exr)
cli_test(json_directory 2 "bad: is a directory, expected a file" -- ${BK} check ${BAD})
hostile_test(fit_file_long_line 2 "long_line.fit: line 1, column [0-9]+: expected \"name = Aggregate" -- ${BK} import ${HOSTILE}/long_line.fit --list)
hostile_test(fit_file_long_name 2 "long_name.fit: line 1, column [0-9]+: expected \"name = Aggregate" -- ${BK} import ${HOSTILE}/long_name.fit --list)
cli_test(fit_file_bad_number 2 "bad_number.fit: line 2, column 55: expected a finite number, found \"--\"" -- ${BK} import ${BAD}/bad_number.fit --list)
cli_test(fit_file_overflow 2 "overflow_number.fit: line 1, column [0-9]+: expected a finite number, found \"1e999\"" -- ${BK} import ${BAD}/overflow_number.fit blue-acrylic)
cli_test(fit_file_empty 2 "empty.fit: no materials in the file" -- ${BK} import ${BAD}/empty.fit --list)
# D14-D16: a run that fails after writing its first output keeps every existing output
function(keeps_test name code regex files)
  add_test(NAME cli.${name} COMMAND ${KEEPS} ${code} ${regex} ${files} ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS quick)
endfunction()
keeps_test(render_png_fails_keeps_exr 2 "cannot write .*no_such_dir/x.png" ${OUT}/keeps_render/keep_render.exr
           -- ${BK} render sphere_point --width 32 --height 24 -o ${OUT}/keeps_render/keep_render.exr --png ${OUT}/no_such_dir/x.png)
keeps_test(glsl_fragment_fails_keeps_vertex 2 "cannot write .*no_such_dir/x.frag" ${OUT}/keeps_glsl/keep.vert
           -- ${BK} glsl --scene sphere_point --vertex ${OUT}/keeps_glsl/keep.vert -o ${OUT}/no_such_dir/x.frag)
keeps_test(fit_image_fails_keeps_material 2 "cannot write .*no_such_dir/r" ${OUT}/keeps_fit/keep_fit.json
           -- ${BK} fit ${OUT}/rp.astm --model ${M}/red_plastic.json -o ${OUT}/keeps_fit/keep_fit.json --image ${OUT}/no_such_dir/r)
set_tests_properties(cli.fit_image_fails_keeps_material PROPERTIES FIXTURES_REQUIRED rp_astm)
# measured readers: nothing out of range is read silently
cli_test(astm_nan_wavelength 2 "nan_wavelength.astm: line 3: VARS: spectral column \"nannm\": expected a wavelength in \\[360, 830\\] nm" -- ${BK} check ${BAD}/nan_wavelength.astm)
cli_test(astm_infrared_wavelength 2 "infrared_wavelength.astm: line 3: VARS: spectral column \"900nm\"" -- ${BK} check ${BAD}/infrared_wavelength.astm)
cli_test(astm_duplicate_wavelength 2 "duplicate_wavelength.astm: line 3: VARS: spectral column \"500nm\" appears twice" -- ${BK} check ${BAD}/duplicate_wavelength.astm)
cli_test(astm_angle_out_of_range 2 "angle_out_of_range.astm: line 4: column \"theta_s\": angle 1e300 rad out of range" -- ${BK} check ${BAD}/angle_out_of_range.astm)
cli_test(astm_num_points_junk 2 "num_points_junk.astm: line 2: NUM_POINTS: expected a count >= 0, found \"2abc\"" -- ${BK} check ${BAD}/num_points_junk.astm)
cli_test(alta_dim_overflow 2 "dim_overflow.alta: line 1: #DIM: expected" -- ${BK} check ${BAD}/dim_overflow.alta)
cli_test(alta_dim_dout2 2 "dim_dout2.alta: line 1: #DIM: expected .*dout 1 \\(grey\\) or 3 \\(RGB\\)" -- ${BK} check ${BAD}/dim_dout2.alta)
cli_test(alta_rgb_one_column 2 "rgb_one_column.alta: line 4: #PARAM_OUT RGB_COLOR with #DIM dout 1" -- ${BK} check ${BAD}/rgb_one_column.alta)
cli_test(alta_cos_out_of_range 2 "cos_out_of_range.alta: line 5: column 1: COS_TH 1.5 is outside \\[-1, 1\\]" -- ${BK} check ${BAD}/cos_out_of_range.alta)
cli_test(material_name_newline 2 "name_newline.json: key \"name\": expected a name on one line" -- ${BK} measure ${BAD}/name_newline.json --grid astm-like -o ${OUT}/injected.astm)
# options: nan, junk after a number and unbounded sizes are usage errors
cli_test(albedo_phi_nan 2 "--phi-o: expected a finite number, found nan" -- ${BK} albedo ${M}/lambert_white.json --theta-o 10 --phi-o nan)
cli_test(albedo_theta_nan 2 "--theta-o: expected a finite number, found nan" -- ${BK} albedo ${M}/lambert_white.json --theta-o nan)
cli_test(measure_random_unbounded 2 "random:N needs a positive integer N up to 100000000" -- ${BK} measure ${M}/gold_beckmann_smith.json --grid random:100000000000 -o ${OUT}/x.csv)
cli_test(fit_robust_junk 2 "robust loss \"huber:0.5junk\": the scale must be a finite number > 0" -- ${BK} fit ${CMAKE_SOURCE_DIR}/data/measured/pink-felt-1d.alta --model cook-torrance --robust huber:0.5junk)
cli_test(fit_robust_inf 2 "robust loss \"huber:inf\": the scale must be a finite number > 0" "pink-felt" -- ${BK} fit ${CMAKE_SOURCE_DIR}/data/measured/pink-felt-1d.alta --model cook-torrance --robust huber:inf)
# D4: the environment's size is checked from its header, before its pixels are allocated
cli_test(render_huge_environment 2 "huge_header.ppm: header: the image is 60000 x 60000 with 3 channels. at most 16384 x 16384" -- ${BK} render ${BAD}/scene_huge_environment.json -o ${OUT}/x.exr)
# and how many values its file can hold: 74 bytes of interlaced PNG claimed 2.3 GB (fuzz_image ran out of memory on a PNG)
cli_test(render_interlaced_environment 2 "interlaced_huge.png: header: the image is 16384 x 16384 with 4 channels .1073741824 values. in a file of 74 bytes" -- ${BK} render ${BAD}/scene_interlaced_environment.json --allow-paths-outside -o ${OUT}/x.exr)
# an EXR header is walked as OpenEXR reads it: a channel list shorter than its size field
cli_test(render_exr_channel_list 2 "channel_list.exr: byte 51: EXR attribute .* \\(chlist\\) claims 55 bytes. the channel list ends after 19" -- ${BK} render ${BAD}/scene_exr_channel_list.json --allow-paths-outside -o ${OUT}/x.exr)
# D17: a file name that is not UTF-8 is written with U+FFFD in --json instead of throwing
add_test(NAME cli.check_json_non_utf8_name
         COMMAND sh -c "f=\"$1/bad$(printf '\\377')name.json\"; cp \"$2\" \"$f\" && \"$3\" check \"$f\" --json --samples 20000 | grep -q '\"schema\"'"
                 sh ${OUT} ${M}/lambert_white.json ${BK})
set_tests_properties(cli.check_json_non_utf8_name PROPERTIES LABELS quick)
# D13, D27: OBJ values that are not numbers, and vw lines, are refused before tinyobjloader
cli_test(obj_nan_vertex 2 "nan_vertex.obj: line 2: v value 3: expected a finite decimal number .exponent within 300., found \"nan\"" -- ${BK} render ${BAD}/scene_nan_vertex.json -o ${OUT}/x.exr)
cli_test(obj_vw_line 2 "joint.obj: line 4: vw \\(skin weight\\) lines are not supported" -- ${BK} render ${BAD}/scene_joint.json -o ${OUT}/x.exr)
# scene paths stay in the scene's folder and the data directory unless --allow-paths-outside
cli_test(scene_path_outside 2 "scene_outside.json: key \"materials.white\": the path /etc/passwd is outside the scene's folder and the data directory" -- ${BK} render ${BAD}/scene_outside.json -o ${OUT}/x.exr)
cli_test(scene_path_dotdot 2 "scene_dotdot.json: key \"objects\\[0\\].file\": the path ../../data/tetrahedron.obj is outside" -- ${BK} glsl --scene ${BAD}/scene_dotdot.json)
cli_test(scene_path_allowed_outside 2 "passwd: byte [0-9]+: invalid JSON" -- ${BK} render ${BAD}/scene_outside.json --allow-paths-outside -o ${OUT}/x.exr)
cli_test(scene_path_allowed_dotdot 0 "bk_" -- ${BK} glsl --scene ${BAD}/scene_dotdot.json --allow-paths-outside)
cli_test(obj_mtllib_renders 0 "wrote .*mtllib_render.exr" -- ${BK} render ${BAD}/scene_mtllib.json --width 32 --height 24 -o ${OUT}/mtllib_render.exr)
find_program(STRACE strace)
if(STRACE)  # an OBJ's mtllib line opens no file (brdfkit's materials come from the scene)
  add_test(NAME cli.obj_mtllib_opens_nothing
           COMMAND sh -c "\"$1\" -f -e trace=open,openat -o \"$2\" \"$3\" render \"$4\" --width 32 --height 24 -o \"$5\" && ! grep -q probe.mtl \"$2\""
                   sh ${STRACE} ${OUT}/mtllib.strace ${BK} ${BAD}/scene_mtllib.json ${OUT}/mtllib.exr)
  set_tests_properties(cli.obj_mtllib_opens_nothing PROPERTIES LABELS quick)
  # LeakSanitizer cannot run under ptrace ("LeakSanitizer does not work under ptrace"): no leak
  # check under strace; cli.obj_mtllib_renders checks the same run for leaks
  if(BRDFKIT_SANITIZE)
    set_property(TEST cli.obj_mtllib_opens_nothing APPEND PROPERTY ENVIRONMENT ASAN_OPTIONS=detect_leaks=0)
  endif()
endif()
# an error quotes at most a short excerpt of the file
hostile_test(json_long_string_excerpt 2 "long_string.json: expected a JSON object, found the string \"a{39}\\.\\.\\. \\(100002 characters\\)$" -- ${BK} check ${HOSTILE}/long_string.json)


# Hostile input, round 2 (issue 31); each case failed on fcff06e.
# Crashes: a deep sidecar goes through brdfkit's JSON reader (depth 64), for every command
hostile_test(nbrdf_deep_sidecar_measure 2 "deep_sidecar.json: byte [0-9]+: JSON nested deeper than 64 levels" -- ${BK} measure ${HOSTILE}/deep_sidecar.h5 --grid random:50 -o ${OUT}/nbrdf_deep_sidecar_measure.csv)
hostile_test(nbrdf_deep_sidecar_check 2 "deep_sidecar.json: byte [0-9]+: JSON nested deeper than 64 levels" -- ${BK} check ${HOSTILE}/deep_sidecar.h5)
hostile_test(nbrdf_deep_sidecar_fit 2 "deep_sidecar.json: byte [0-9]+: JSON nested deeper than 64 levels" -- ${BK} fit ${HOSTILE}/deep_sidecar.h5)
hostile_test(nbrdf_depth_100_sidecar 2 "deep100_sidecar.json: byte [0-9]+: JSON nested deeper than 64 levels" -- ${BK} measure ${HOSTILE}/deep100_sidecar.h5 --grid random:50 -o ${OUT}/nbrdf_depth_100_sidecar.csv)
# sidecar types: named by key, never a library's message or a silent truncation
hostile_test(nbrdf_units_string 2 "units_string.json: key \"config.layers\\[0\\].config.units\": expected the integer 21, found the string \"21\"" "json.exception" -- ${BK} measure ${HOSTILE}/units_string.h5 --grid random:50 -o ${OUT}/nbrdf_units_string.csv)
hostile_test(nbrdf_units_float 2 "units_float.json: key \"config.layers\\[0\\].config.units\": expected the integer 21, found the number 21.5" -- ${BK} measure ${HOSTILE}/units_float.h5 --grid random:50 -o ${OUT}/nbrdf_units_float.csv)
hostile_test(nbrdf_array_sidecar 2 "array_sidecar.json: expected a Keras model \\(a JSON object\\), found an array of 3" "json.exception" -- ${BK} measure ${HOSTILE}/array_sidecar.h5 --grid random:50 -o ${OUT}/nbrdf_array_sidecar.csv)
# a layer the reader does not use is refused; a network whose output overflows is an error
hostile_test(nbrdf_fourth_layer 2 "dense_4.h5: group \"dense_4\": layer \"dense_4\" is not one of the 6-21-21-3 network's" -- ${BK} measure ${HOSTILE}/dense_4.h5 --grid random:50 -o ${OUT}/nbrdf_fourth_layer.csv)
hostile_test(nbrdf_overflow 2 "overflow.h5: wi \\([-0-9.e, ]+\\), wo \\([-0-9.e, ]+\\): the network's output is not finite" -- ${BK} measure ${HOSTILE}/overflow.h5 --grid random:2000 -o ${OUT}/nbrdf_overflow.csv)
# endless input: every reader is bounded by its format, and names the file
cli_test(eval_dev_zero 2 "/dev/zero: byte 16777217: longer than the 16777216 bytes a material file may have" -- ${BK} eval /dev/zero --wi 0,0,1 --wo 0,0,1)
add_test(NAME cli.table_dev_zero COMMAND sh -c "ln -sf /dev/zero \"$2/zero.csv\" && exec \"$3\" 2 \"zero.csv: line 1: longer than 1048576 bytes\" -- \"$4\" check \"$2/zero.csv\""
         sh ${OUT} ${OUT} ${EXPECT} ${BK})
set_tests_properties(cli.table_dev_zero PROPERTIES LABELS quick)
# NaN options: every floating-point option refuses it, naming the option (outputs.sh nan_options
# finds them all from the help); these four were accepted or blamed the data file
cli_test(measure_noise_nan 2 "--noise: expected a finite number, found nan" -- ${BK} measure ${M}/red_plastic.json --grid astm-like --noise nan -o ${OUT}/measure_noise_nan.astm)
cli_test(measure_max_theta_nan 2 "--max-theta: expected a finite number, found nan" -- ${BK} measure ${M}/red_plastic.json --grid astm-like --max-theta nan -o ${OUT}/measure_max_theta_nan.astm)
cli_test(measure_missing_nan 2 "--missing: expected a finite number, found nan" -- ${BK} measure ${M}/red_plastic.json --grid astm-like --missing nan -o ${OUT}/measure_missing_nan.astm)
cli_test(fit_cutoff_nan 2 "--cutoff: expected a finite number, found nan" -- ${BK} fit ${CMAKE_SOURCE_DIR}/data/measured/cayman.astm --cutoff nan)
add_test(NAME cli.every_float_option_refuses_nan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/nan_options.sh ${BK})
set_tests_properties(cli.every_float_option_refuses_nan PROPERTIES LABELS quick)
# the template's error names the template
cli_test(fit_three_lobe_template 2 "three_lobes.json: key \"lobes\": the fitter takes at most 2 specular lobes" "cayman" -- ${BK} fit ${CMAKE_SOURCE_DIR}/data/measured/cayman.astm --model ${BAD}/three_lobes.json)
# a scene naming a file that is not there is bad for every command
cli_test(glsl_scene_missing_mesh 2 "scene_missing_mesh.json: key \"objects\\[0\\].file\": no such file: .*no_such_mesh.obj" -- ${BK} glsl --scene ${BAD}/scene_missing_mesh.json)
cli_test(render_scene_missing_mesh 2 "scene_missing_mesh.json: key \"objects\\[0\\].file\": no such file" -- ${BK} render ${BAD}/scene_missing_mesh.json -o ${OUT}/x.exr)
# issue 38, part 4: a fit the data cannot determine says so and exits 1, whatever its residual
cli_test(fit_three_samples_underdetermined 1 "UNDERDETERMINED: 3 samples for 4 free parameters per colour channel \\(8 in all\\). the data cannot fix this model's parameters \\(its metrics say nothing: fewer constraints than unknowns" "good fit" -- ${BK} fit ${BAD}/three_samples.csv --model cook-torrance -o ${OUT}/three_samples_fit.json)
cli_test(fit_two_directions_underdetermined 1 "UNDERDETERMINED: 2 distinct \\(wi, wo\\) pairs for 4 free parameters per colour channel.*fewer constraints than unknowns" "good fit" -- ${BK} fit ${BAD}/two_directions.csv --model cook-torrance -o ${OUT}/two_dirs_fit.json)
# a fitted material is named after its data file, then its template (GGX data with a Beckmann
# template: the polish, no longer cut off at 25 iterations, converges at 44 to an eta_r of 0.013
# where J^T J is singular, so the fit is underdetermined and exits 1; it is still named)
cli_test(measure_gold_ggx 0 "wrote" -- ${BK} measure ${M}/gold_ggx.json --grid astm-like --noise 0.01 -o ${OUT}/gold_ggx_named.astm)
set_tests_properties(cli.measure_gold_ggx PROPERTIES FIXTURES_SETUP gold_ggx_astm)
cli_test(fit_named_after_data 1 "\"name\": \"gold_ggx_named_gold\"" -- ${BK} fit ${OUT}/gold_ggx_named.astm --model ${M}/gold_beckmann_smith.json --json --starts 2)
set_tests_properties(cli.fit_named_after_data PROPERTIES FIXTURES_REQUIRED gold_ggx_astm)
# outputs: one transaction (outputs.sh, one folder per case)
foreach(case fsize fifo device directory input same long_name sigterm)
  add_test(NAME cli.outputs_${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outputs.sh ${case} ${BK} ${OUT}/outputs ${M})
  set_tests_properties(cli.outputs_${case} PROPERTIES LABELS quick)
endforeach()

brdfkit_sanitizer_env()

# The longest CLI tests (full-grid fits: 17-65 s each under the sanitizers) start first when
# ctest -j runs without timings of its own (a fresh clone), so that none is left running alone at
# the end of the suite; after a run, ctest's measured costs take over.
set_tests_properties(cli.fit_merl_per_channel_nk cli.fit_lobes_2 cli.fit_nbrdf cli.fit_two_lobes
                     cli.render_samples_floor_fit PROPERTIES COST 1000)

# OpenPBR's F82-tint Fresnel (issue 34): the metals of data/nk as its parameters, with each
# curve's error and gold's out-of-gamut red; a curve that leaves [0, 1] is refused, exit 2
cli_test(metals_table 0 "Cu_Johnson +0\\.9318 0\\.6227 0\\.5223 +0\\.9819 0\\.9469 0\\.9449 +0\\.01109" -- ${BK} metals)
cli_test(metals_gold_refused 0 "Au_Johnson: f0_r 1\\.038 is outside \\[0, 1\\] \\(outside the sRGB gamut\\)" -- ${BK} metals)
cli_test(metals_json 0 "\"refused\": null" -- ${BK} metals --json)
# a metal by name (issue 33, item 10): the conductor's eta, k per channel, its error, and the
# materials that name one
cli_test(metals_conductor_table 0 "Au_Johnson +0\\.01 0\\.4999 1\\.473 +20 2\\.264 1\\.776 +0\\.03771 +1 +r" -- ${BK} metals)
cli_test(metals_json_conductor 0 "\"conductor\": \\{" -- ${BK} metals --json)
cli_test(check_gold_named 0 "gold_named: cook_torrance ggx smith_correlated \\(exact\\), conductor Fresnel" "FAIL" -- ${BK} check ${M}/gold_named.json)
cli_test(eval_gold_named 0 "F = \\(0\\.9999[0-9]*, 0\\.7289[0-9]*, 0\\.3642[0-9]*\\)" -- ${BK} eval ${M}/gold_named.json --wi 0,0,1 --wo 0,0,1)
cli_test(metal_unknown 2 "metal_unknown.json: key \"fresnel.material\": unknown metal \"Brass\": the metals are Ag_Johnson, Al_McPeak" -- ${BK} check ${BAD}/metal_unknown.json)
cli_test(metal_two_tables 2 "metal_two_tables.json: key \"fresnel.material\": \"Al\" has 2 tables: name one, \"Al_McPeak\", \"Al_Rakic\"" -- ${BK} check ${BAD}/metal_two_tables.json)
cli_test(gold_f82_named 2 "gold_f82_named.json: key \"fresnel.material\": Au_Johnson's f0_r 1\\.03761493 is not in \\[0, 1\\] \\(outside the sRGB gamut, see brdfkit metals\\): the exact \"conductor\" takes this metal" -- ${BK} check ${BAD}/gold_f82_named.json)
cli_test(f82_curve_below_zero 2 "f82_negative.json: key \"fresnel.f82_tint\": the F82-tint curve of f0 0\\.040000 and f82_tint 0\\.000000 is below 0 at cos theta = 0\\.14.* \\(channel g\\): raise the tint or f0" -- ${BK} check ${BAD}/f82_negative.json)
cli_test(check_copper_f82 0 "copper_f82: cook_torrance ggx smith_correlated \\(exact\\), f82_tint Fresnel" "FAIL" -- ${BK} check ${M}/copper_f82.json)
