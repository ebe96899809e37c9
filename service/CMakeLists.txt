# raymcl_service: LCM adapters, config, the localization pipeline (filled in by the LCM work).
