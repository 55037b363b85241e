/*
 * cormp status codes.
 *
 * One enum for the whole project: CORMP_OK is zero, every error is negative,
 * so `if (st < 0)` is the error test everywhere. Functions returning a status
 * are marked CORMP_CHECK so that a dropped result is a compiler warning (and,
 * with -Werror, a build failure).
 */
#ifndef CORMP_STATUS_H
#define CORMP_STATUS_H

#if defined(__GNUC__) || defined(__clang__)
#define CORMP_CHECK __attribute__((warn_unused_result))
#else
#define CORMP_CHECK
#endif

typedef enum {
    CORMP_OK = 0,
    CORMP_ERR_NULL = -1,          /* a required pointer argument was NULL */
    CORMP_ERR_NOT_FINITE = -2,    /* a NaN or Inf reached a numeric field */
    CORMP_ERR_RANGE = -3,         /* a value outside its documented range (size <= 0, speed < 0, ...) */
    CORMP_ERR_CAPACITY = -4,      /* a count over its capacity constant */
    CORMP_ERR_ENUM = -5,          /* an enum value that is not one of its members */
    CORMP_ERR_TIME = -6,          /* time went backwards or did not advance */
    CORMP_ERR_STALE = -7,         /* an input is older than its staleness limit */
    CORMP_ERR_MISSING = -8,       /* a required input was never received */
    CORMP_ERR_CONFIG = -9,        /* a parameter or config file entry is invalid */
    CORMP_ERR_DECODE = -10,       /* a message could not be decoded */
    CORMP_ERR_SEQUENCE = -11,     /* sequence number repeated or went backwards */
    CORMP_ERR_IO = -12,           /* a file or socket operation failed */
    CORMP_ERR_NO_EGO_LANE = -13,  /* the road has no lane with relative index 0 */
    CORMP_ERR_DUPLICATE = -14     /* two entries share an id that must be unique */
} cormp_status_t;

/* Short stable identifier of a status ("ok", "not_finite", ...); never NULL. */
const char *cormp_status_str(cormp_status_t st);

#endif /* CORMP_STATUS_H */
