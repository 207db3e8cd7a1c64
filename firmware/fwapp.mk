# The chip-independent control application (firmware/app.c and its parts).
#   FW_CODEC_SRCS  the telemetry wire format (firmware/codec/): one source for
#                  board and host, the one part of firmware/ the host tools include
#   FW_APP_SRCS    what a board image links besides model/ and its HAL
FW_CODEC_SRCS := firmware/codec/telemetry.c firmware/codec/cobs.c firmware/codec/crc32.c
FW_APP_SRCS := firmware/app.c firmware/encoder.c firmware/estimator.c firmware/release.c \
    firmware/shadow.c firmware/tick_ring.c \
    firmware/predictor.c firmware/servo.c firmware/commands.c \
    firmware/text_out.c firmware/reply.c firmware/command_input.c firmware/command_loop.c \
    firmware/command_staging.c \
    firmware/tick_watch.c firmware/safety.c firmware/param_block.c firmware/param_store.c \
    firmware/param_store_text.c $(FW_CODEC_SRCS)
# What a board image of it links besides its board's sources, and its
# flags (firmware/firmware.mk): main.c's bring-up, the model with the
# firmware's delay-line capacity.
fw_app_float_SRCS := firmware/main.c $(FW_APP_SRCS) $(MODEL_SRCS)
fw_app_float_CFLAGS := -DMODEL_DELAY_CAPACITY=512u

# rollsim decode: the telemetry codec compiled into the host tool.
rollsim_SRCS += host-sim/decode.c $(FW_CODEC_SRCS)
