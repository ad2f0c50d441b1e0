#include "ismpc_status.h"

const char *ismpc_status_str(ismpc_status s)
{
    switch (s) {
    case ISMPC_OK: return "ok";
    case ISMPC_ERR_ARG: return "invalid argument";
    case ISMPC_ERR_DIMS: return "dimensions exceed the workspace";
    case ISMPC_ERR_MEMORY: return "memory too small or misaligned";
    case ISMPC_ERR_PARAM: return "invalid parameter";
    case ISMPC_ERR_PARSE: return "parse error";
    case ISMPC_ERR_NUMERIC: return "numerical error (NaN/inf or not positive definite)";
    case ISMPC_ERR_UNSUPPORTED: return "unsupported request";
    }
    return "unknown status";
}
