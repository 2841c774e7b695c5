/* validate.c — placeholder until the checks land. */
#include "bake/validate.h"

bake_result bake_validate(const bake_mesh *mesh, const bake_validate_desc *desc,
                          bake_report **out, bake_error *err)
{
    (void)mesh;
    (void)desc;
    *out = NULL;
    return bake_error_set(err, BAKE_ERR_UNSUPPORTED, "validation not built yet");
}
