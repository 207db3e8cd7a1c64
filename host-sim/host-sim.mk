# rollsim, the host tools: simulate and demo (and, from other folders'
# fragments, the identification and firmware tools).
HOST_IO_SRCS := host-sim/numtext.c host-sim/textlines.c host-sim/atomic_file.c
# paramfile.c reads and writes the keys of the board's param command
# (model/param_keys.c, in MODEL_SRCS): one table for both.
HOST_SIM_SRCS := host-sim/riglog.c host-sim/paramfile.c host-sim/svgplot.c \
    host-sim/model_errors.c host-sim/sim.c host-sim/trace_out.c host-sim/release_stats.c \
    $(HOST_IO_SRCS)

HOST_PROGRAMS += rollsim
rollsim_SRCS += host-sim/main.c host-sim/simulate.c host-sim/demo.c host-sim/compare.c $(HOST_SIM_SRCS) $(MODEL_SRCS)

# make demo: the paper's cases into out/ (README).
demo: build/host/rollsim
	build/host/rollsim demo --out out
