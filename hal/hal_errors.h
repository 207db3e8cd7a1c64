#ifndef HAL_ERRORS_H
#define HAL_ERRORS_H

enum hal_error {
    HAL_OK = 0,
    HAL_EINVAL = -1,   /* a configuration value the hardware cannot realise */
    HAL_ETIMEOUT = -2, /* a peripheral did not become ready in time */
    HAL_EIO = -3,      /* the backend could not reach its data (replay file) */
};

#endif
