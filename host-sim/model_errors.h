/* Names and explanations of the model's validation errors, for messages. */
#ifndef HOST_SIM_MODEL_ERRORS_H
#define HOST_SIM_MODEL_ERRORS_H

/* "MODEL_EDT" for MODEL_EDT, ...; "MODEL_E?" for a code the
 * model does not define. */
const char *model_error_name(int err);

/* One line on what the error means and what to change. */
const char *model_error_text(int err);

#endif
