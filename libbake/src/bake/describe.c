/* describe.c — the description of a bake that the asset's META and the bake's report
 * (`furbake bake --json`) share: one function builds it, both embed it, so the two
 * cannot tell different stories about the same bake. */
#include "bake/asset.h"
#include "bake_internal.h"

#include <cJSON.h>
#include <string.h>

cJSON *bake__fur_uv_describe(const bake_stats *stats)
{
    cJSON *fu = cJSON_CreateObject();
    if (!fu)
        return NULL;
    cJSON_AddBoolToObject(fu, "repacked", stats->repacked);
    if (stats->repacked) {
        cJSON_AddStringToObject(fu, "reason", stats->layout_reason < BAKE_CHECK_COUNT_
                                                  ? bake_check_code(stats->layout_reason) : "requested");
        cJSON_AddNumberToObject(fu, "gutter_texels", stats->layout_gutter_texels);
        cJSON_AddNumberToObject(fu, "charts", stats->charts);
        cJSON_AddNumberToObject(fu, "efficiency", stats->efficiency);
        cJSON_AddNumberToObject(fu, "split_vertices", stats->layout_split_vertices);
    }
    return fu;
}

char *bake_stats_fur_uv_json(const bake_stats *stats)
{
    if (!stats)
        return NULL;
    cJSON *fu = bake__fur_uv_describe(stats);
    char *text = fu ? cJSON_PrintUnformatted(fu) : NULL;
    cJSON_Delete(fu);
    if (!text)
        return NULL;
    /* bake_free's text, not cJSON's: the caller frees what the library returns one way */
    size_t n = strlen(text) + 1;
    char *out = bake__malloc(n);
    if (out)
        memcpy(out, text, n);
    cJSON_free(text);
    return out;
}
