Header header
ClassifiedScan[] scans
