# LCM message types (filled in by the LCM-service work).
