# The chip-independent control application (firmware/app.c and its parts).
#   FW_CODEC_SRCS  the telemetry wire format: one source for board and host
#   FW_APP_SRCS    what a board image links besides model/ and its HAL
#   HAL_HOST_SRCS  the fake HAL for host tests and fw_replay
FW_CODEC_SRCS := firmware/telemetry.c firmware/cobs.c firmware/crc32.c
FW_APP_SRCS := firmware/app.c firmware/encoder.c firmware/estimator.c firmware/release.c \
    firmware/shadow.c firmware/tick_ring.c \
    firmware/predictor.c firmware/servo.c firmware/commands.c \
    firmware/text_out.c firmware/reply.c firmware/command_input.c firmware/command_loop.c \
    firmware/command_staging.c \
    firmware/tick_watch.c firmware/safety.c firmware/param_block.c firmware/param_store.c \
    firmware/param_store_text.c $(FW_CODEC_SRCS)
HAL_HOST_SRCS := hal/host/hal_fake.c hal/host/flash_fake.c

# rollsim decode: the telemetry codec compiled into the host tool.
rollsim_SRCS += host-sim/decode.c $(FW_CODEC_SRCS)

# fw_replay: the application on a rig log through the fake HAL (README).
HOST_PROGRAMS += fw_replay
fw_replay_SRCS += hal/host/fw_replay.c $(FW_APP_SRCS) $(HAL_HOST_SRCS) $(MODEL_SRCS) \
    host-sim/riglog.c $(HOST_IO_SRCS)
